// Mesh files in and out: loading bodies from PLY (our own reader, pipeline/ply_reader) and
// OBJ/STL/glTF/... (assimp, whose headers stay in mesh_io.cpp), and encoding a bare material
// mesh as binary PLY.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "tracker/surface_mesh.hpp"

namespace meniscus::pipeline {

/// Loads every triangle of a mesh file as one mesh of material m, with identical vertices
/// joined. Throws InputError "<file>: <reason>" when the file is missing or unreadable.
tracker::SurfaceMesh load_mesh_file(const std::filesystem::path& file, tracker::MaterialId m);

/// Binary little-endian PLY of one material's mesh (vertices and triangles only; pipeline/ply_writer).
std::vector<std::uint8_t> encode_ply(const tracker::MaterialMesh& mesh);

}  // namespace meniscus::pipeline
