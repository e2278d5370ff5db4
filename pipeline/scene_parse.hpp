// Scene file v1 -> SceneDesc, with every error collected and located (scenes/SCHEMA.md).
#pragma once

#include <filesystem>
#include <string>

#include "pipeline/scene_desc.hpp"

namespace meniscus::pipeline {

/// Reads and validates a scene file; throws InputError with one line per problem.
SceneDesc load_scene(const std::filesystem::path& file);

/// Validates scene JSON text; `source` names it in messages, `base_dir` resolves mesh files.
SceneDesc parse_scene(const std::string& text, const std::string& source,
                      const std::filesystem::path& base_dir);

}  // namespace meniscus::pipeline
