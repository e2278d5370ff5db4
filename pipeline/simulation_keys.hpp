// The scene keys that decide what a simulation computes, so that a checkpoint is used only by
// the scene that made it (issue "Long runs"): every key of the file but the ones that only say
// how frames are drawn or written (camera, environment, output, a material's optical
// properties, the frame count), and the bytes of every mesh file a body reads.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace meniscus::pipeline {

using SimulationKeys = std::map<std::string, std::string>;  ///< JSON pointer -> value as JSON text

/// The keys of a scene's JSON (after command-line overrides); `base_dir` resolves mesh files.
SimulationKeys simulation_keys(const nlohmann::json& scene, const std::filesystem::path& base_dir);

/// A 64-bit FNV-1a hash of the keys and values, in key order.
std::uint64_t simulation_hash(const SimulationKeys& keys);

/// The keys whose values differ between two sets (or that only one has), in key order.
std::vector<std::string> differing_keys(const SimulationKeys& a, const SimulationKeys& b);

}  // namespace meniscus::pipeline
