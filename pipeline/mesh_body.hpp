// A mesh-file body as a scene places it: loaded (pipeline/mesh_io.*), scaled and moved, turned
// outward, and checked closed, manifold and inside the domain. Its own file so that the mesh
// fuzzer (fuzz/) reaches exactly what `meniscus validate` does to a body's file.
#pragma once

#include <optional>

#include "pipeline/input_error.hpp"
#include "pipeline/scene_desc.hpp"
#include "tracker/surface_mesh.hpp"

namespace meniscus::pipeline {

/// The body's outward mesh of material `mat`; nullopt after reporting the problem to `diag`.
std::optional<tracker::SurfaceMesh> load_body_mesh(const BodyDesc& d, const MaterialDesc& mat, const Aabb& domain,
                                                   Diagnostics& diag);

}  // namespace meniscus::pipeline
