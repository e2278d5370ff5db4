// Binary little-endian PLY of one exported mesh: float x y z, then nx ny nz and vx vy vz when
// the mesh carries them, and triangles as `vertex_indices` (list uchar int), so that assimp,
// Blender and Houdini read it as it is.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/export_mesh.hpp"
#include "tracker/particles.hpp"

namespace meniscus::pipeline {

/// `comments` become header comment lines (no line breaks in them).
std::vector<std::uint8_t> encode_ply(const ExportMesh& mesh, const std::vector<std::string>& comments = {});

/// One material's §7 particles as a point cloud: a vertex element of float x y z, radius and
/// vx vy vz, no faces (positions and velocities turned to `up`).
std::vector<std::uint8_t> encode_particle_ply(const std::vector<tracker::Particle>& particles, UpAxis up);

}  // namespace meniscus::pipeline
