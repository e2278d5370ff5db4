// libFuzzer target: mesh file bytes -> a mesh-file body (pipeline/mesh_body.*): our PLY reader
// or assimp's OBJ or STL importer, welding, placement and the closed-manifold check, as
// `meniscus validate` does them. A rejection must keep fuzz/error_lines.hpp; an accepted mesh must be closed,
// manifold and finite, since the tracker trusts it from then on.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "fuzz/error_lines.hpp"
#include "pipeline/mesh_body.hpp"
#include "tracker/mesh_validate.hpp"

namespace {

namespace fs = std::filesystem;
using namespace meniscus;

fs::path g_dir;

// assimp picks its importer by the file name, so the input gets the extension a user's file of
// that content would carry: PLY by its magic, STL by "solid" or binary bytes, else OBJ.
std::string extension_of(std::string_view bytes) {
  if (bytes.starts_with("ply")) return ".ply";
  if (bytes.starts_with("solid") || bytes.substr(0, 84).find('\0') != std::string_view::npos) return ".stl";
  return ".obj";
}

void fail(const std::string& what) {
  std::fprintf(stderr, "accepted mesh rule broken: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_dir = fs::temp_directory_path() / ("meniscus-fuzz-mesh-" + std::to_string(getpid()));
  fs::create_directories(g_dir);
  std::atexit([] {
    std::error_code ec;
    fs::remove_all(g_dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  pipeline::BodyDesc body;
  body.pointer = "/bodies/0";
  body.file = g_dir / ("body" + extension_of(bytes));
  // One file at a time: an OBJ's mtllib must not find the previous input (runs would depend on
  // each other and findings would not replay).
  for (const char* ext : {".obj", ".ply", ".stl"}) fs::remove(g_dir / ("body" + std::string(ext)));
  if (std::FILE* f = std::fopen(body.file.c_str(), "wb")) {
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  }
  pipeline::MaterialDesc water;
  water.id = tracker::kFirstLiquid;
  Aabb domain;
  domain.extend(Vec3::Constant(-1e6));
  domain.extend(Vec3::Constant(1e6));
  pipeline::Diagnostics diag("scene.json");
  const auto mesh = pipeline::load_body_mesh(body, water, domain, diag);
  try {
    diag.throw_if_any();
  } catch (const pipeline::InputError& e) {
    meniscus::fuzz::check_error_lines(e.messages());
    if (mesh) fail("a mesh returned with an error");
    return 0;
  }
  if (!mesh) fail("no mesh and no error");
  for (const Vec3& p : mesh->positions()) {
    if (!p.allFinite()) fail("a vertex that is not finite");
  }
  const std::string defect = tracker::validate(*mesh).first_defect();
  if (!defect.empty()) fail(defect);
  return 0;
}
