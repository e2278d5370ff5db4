// Scene file v1 -> SceneDesc, with every error collected and located (scenes/SCHEMA.md).
#pragma once

#include <filesystem>
#include <string>

#include "pipeline/scene_desc.hpp"

namespace meniscus::pipeline {

/// What the command line overrides in a scene (`--resolution`, `--image-size`), written into
/// the scene's JSON before it is validated, so that every usual check applies to them.
struct SceneOverrides {
  int resolution = 0;  ///< > 0: the finest grid's; a fluid `resolution` in the file scales with it
  int image_width = 0, image_height = 0;  ///< > 0: the preview's, path tracer's and turntable's
};

/// Reads and validates a scene file; throws InputError with one line per problem.
SceneDesc load_scene(const std::filesystem::path& file, const SceneOverrides& overrides = {});

/// Validates scene JSON text; `source` names it in messages, `base_dir` resolves mesh files.
SceneDesc parse_scene(const std::string& text, const std::string& source,
                      const std::filesystem::path& base_dir, const SceneOverrides& overrides = {});

}  // namespace meniscus::pipeline
