// What every mesh export writes (PLY, glTF, VDB): a material's closed mesh with per-vertex
// normals and velocities, in the export's up axis. Built once per frame and shared by the
// writers, so that every format holds the same surface.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "pipeline/initial_surfaces.hpp"
#include "pipeline/scene_desc.hpp"
#include "tracker/surface_mesh.hpp"
#include "tracker/velocity_field.hpp"

namespace meniscus::pipeline {

struct ExportMesh {
  std::string name;  ///< the material's name: file, node and grid names
  int material = 0;  ///< index into SceneDesc::materials
  std::vector<Vec3> positions;
  std::vector<std::array<int, 3>> triangles;
  std::vector<Vec3> normals;     ///< per vertex, unit; empty when not exported
  std::vector<Vec3> velocities;  ///< per vertex, scene units per second; empty when not exported
  /// Vertices from this index on were contoured from RLS regions and lie on edges of the lattice
  /// (rls_origin, rls_h), in the export's frame; -1: none.
  int rls_first_vertex = -1;
  Vec3 rls_origin = Vec3::Zero();
  double rls_h = 0.0;
};

/// Area-weighted vertex normals of a closed, outward-oriented mesh (unit; zero where a vertex
/// has no area around it).
std::vector<Vec3> vertex_normals(const std::vector<Vec3>& positions, const std::vector<std::array<int, 3>>& triangles);

/// A point or direction in meniscus's y-up frame as the export's up axis sees it: z-up turns
/// (x, y, z) into (x, -z, y), as Blender's own glTF importer does.
inline Vec3 to_up_axis(const Vec3& v, UpAxis up) { return up == UpAxis::z ? Vec3(v.x(), -v.z(), v.y()) : v; }
/// The inverse of to_up_axis.
inline Vec3 from_up_axis(const Vec3& v, UpAxis up) { return up == UpAxis::z ? Vec3(v.x(), v.z(), -v.y()) : v; }

/// The frame's liquids as the scene's export settings ask: normals, the velocity of `u` at
/// time t (when u is given and velocities are asked for), in the export's up axis.
std::vector<ExportMesh> export_liquids(const SceneDesc& scene, const tracker::FrameSurfaces& surfaces,
                                       const tracker::VelocityField* u, double t);
/// The solid bodies, one mesh per solid material (its bodies joined), with normals, no velocity.
std::vector<ExportMesh> export_solids(const SceneDesc& scene, const std::vector<SolidMesh>& solids);

}  // namespace meniscus::pipeline
