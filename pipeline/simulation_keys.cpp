// Simulation keys: the flattened scene less what only the renderers and writers read.
#include "pipeline/simulation_keys.hpp"

#include "base/binary_stream.hpp"

#include <array>
#include <fstream>
#include <iterator>
#include <string_view>
#include <vector>

namespace meniscus::pipeline {
namespace {

bool starts_with_key(std::string_view pointer, std::string_view prefix) {
  return pointer.substr(0, prefix.size()) == prefix && (pointer.size() == prefix.size() || pointer[prefix.size()] == '/');
}

// How a frame is drawn and written, not what is simulated.
bool render_only(std::string_view pointer) {
  for (std::string_view top : {"/version", "/name", "/camera", "/environment", "/output", "/time/frames"}) {
    if (starts_with_key(pointer, top)) return true;
  }
  constexpr std::string_view materials = "/materials/";
  if (pointer.substr(0, materials.size()) != materials) return false;
  const size_t slash = pointer.find('/', materials.size());
  if (slash == std::string_view::npos) return false;
  const std::string_view key = pointer.substr(slash);
  constexpr std::array<std::string_view, 8> optical{"/color", "/ior", "/opacity", "/surface", "/albedo",
                                                    "/attenuation_color", "/attenuation_distance", "/priority"};
  for (std::string_view o : optical) {
    if (starts_with_key(key, o)) return true;
  }
  return false;
}

}  // namespace

SimulationKeys simulation_keys(const nlohmann::json& scene, const std::filesystem::path& base_dir) {
  SimulationKeys keys;
  if (!scene.is_object()) return keys;
  const nlohmann::json flat = scene.flatten();
  for (const auto& [pointer, value] : flat.items()) {
    if (!render_only(pointer)) keys[pointer] = value.dump();
  }
  // A mesh file's bytes decide the body as much as its name does.
  const auto bodies = scene.find("bodies");
  if (bodies == scene.end() || !bodies->is_array()) return keys;
  for (size_t i = 0; i < bodies->size(); ++i) {
    const auto& b = (*bodies)[i];
    if (!b.is_object() || !b.contains("file") || !b["file"].is_string()) continue;
    // Only a regular file: a device such as /dev/zero would never end (loading it fails later,
    // with its own error line).
    const std::filesystem::path file = base_dir / b["file"].get<std::string>();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) continue;
    std::ifstream in(file, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), {}};
    keys["/bodies/" + std::to_string(i) + "/file (contents)"] = std::to_string(fnv1a(bytes));
  }
  return keys;
}

std::uint64_t simulation_hash(const SimulationKeys& keys) {
  std::uint64_t h = fnv1a("meniscus simulation keys");
  for (const auto& [k, v] : keys) {
    h = fnv1a(k, h);
    h = fnv1a(std::string_view("\0", 1), h);
    h = fnv1a(v, h);
    h = fnv1a(std::string_view("\n", 1), h);
  }
  return h;
}

std::vector<std::string> differing_keys(const SimulationKeys& a, const SimulationKeys& b) {
  std::vector<std::string> out;
  auto i = a.begin();
  auto j = b.begin();
  while (i != a.end() || j != b.end()) {
    if (j == b.end() || (i != a.end() && i->first < j->first)) {
      out.push_back((i++)->first);
    } else if (i == a.end() || j->first < i->first) {
      out.push_back((j++)->first);
    } else {
      if (i->second != j->second) out.push_back(i->first);
      ++i, ++j;
    }
  }
  return out;
}

}  // namespace meniscus::pipeline
