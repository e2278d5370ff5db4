// Helpers for pipeline tests: a small valid scene, temp folders, and error capture.
#pragma once

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "pipeline/input_error.hpp"
#include "pipeline/scene_parse.hpp"

namespace meniscus::pipeline::testing {

inline nlohmann::json small_scene() {
  return nlohmann::json::parse(R"({
    "name": "small",
    "domain": {"min": [0, 0, 0], "max": [1, 1, 1]},
    "resolution": 32,
    "materials": [
      {"name": "water", "kind": "liquid", "density": 1000, "color": [0.2, 0.4, 0.9]},
      {"name": "oil", "kind": "liquid", "density": 900, "color": [0.9, 0.7, 0.1]}
    ],
    "bodies": [
      {"shape": "sphere", "center": [0.3, 0.5, 0.5], "radius": 0.15, "material": "water"},
      {"shape": "sphere", "center": [0.7, 0.5, 0.5], "radius": 0.12, "material": "oil"}
    ],
    "velocity": {"type": "curl_noise", "seed": 3, "scale": 0.8, "amplitude": 0.1},
    "time": {"fps": 24, "frames": 3},
    "output": {"image_size": [96, 72]}
  })");
}

/// A fresh folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("meniscus-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

/// All error lines of parsing `text`, joined by newlines; "" if it parsed.
inline std::string parse_errors(const std::string& text, const std::filesystem::path& base = ".") {
  try {
    parse_scene(text, "scene.json", base);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace meniscus::pipeline::testing
