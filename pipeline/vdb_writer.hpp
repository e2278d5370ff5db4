// OpenVDB file of a frame: per mesh a narrow-band signed-distance grid named after its
// material (negative inside, class level set), and, when a velocity field is given, a
// `velocity` vector grid over the union of those bands. OpenVDB's headers stay in the .cpp.
#pragma once

#include <string>
#include <vector>

#include "pipeline/export_mesh.hpp"
#include "tracker/velocity_field.hpp"

namespace meniscus::pipeline {

struct VdbOptions {
  double voxel = 1.0;       ///< voxel size, scene units
  double half_width = 3.0;  ///< narrow band half width, voxels
  UpAxis up_axis = UpAxis::y;  ///< the meshes' up axis (the velocity is sampled in meniscus's)
};

/// The .vdb file's bytes (velocity sampled from `u` at time t; no velocity grid when u is null).
std::string encode_vdb(const std::vector<ExportMesh>& meshes, const VdbOptions& options,
                       const tracker::VelocityField* u, double t);

}  // namespace meniscus::pipeline
