// PLY files read by the project itself: ASCII and binary (either byte order), any scalar type,
// the vertex element's x, y, z and the face element's vertex_indices (polygons fanned into
// triangles); other elements and properties are skipped. Why not assimp: under the fuzzer
// (fuzz/mesh_body_fuzz.cpp) its PLY importer looped forever, aborted, freed memory it never
// allocated and asked for 50 GB on a five-digit count; our own format goes through this strict
// reader, which bounds every count by the bytes the file has.
#pragma once

#include <array>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "base/vec.hpp"

namespace meniscus::pipeline {

struct PlyMesh {
  std::vector<Vec3> positions;
  std::vector<std::array<int, 3>> triangles;  ///< every index in range
  std::vector<double> radius;                 ///< per vertex, when the vertex element has a `radius`
};

/// What is wrong with a PLY file, in one short line that names the line or the element.
class PlyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses a whole PLY file. Throws PlyError on anything malformed, out of range or truncated.
PlyMesh read_ply(std::string_view bytes);
/// A point cloud: a vertex element (x, y, z, and `radius` if there is one); faces are not needed.
PlyMesh read_ply_points(std::string_view bytes);

}  // namespace meniscus::pipeline
