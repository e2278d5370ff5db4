// Body meshes in (PLY by pipeline/ply_reader, the rest by assimp) and PLY export of material meshes.
#include "pipeline/json_reader.hpp"
#include "pipeline/mesh_io.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <cctype>
#include <iterator>
#include <string_view>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <system_error>

#include "pipeline/input_error.hpp"
#include "pipeline/ply_reader.hpp"
#include "pipeline/ply_writer.hpp"

namespace meniscus::pipeline {

namespace {

// assimp's reasons can quote the file; one short line of them is enough to say what is wrong.
std::string short_reason(std::string reason) {
  constexpr size_t kMax = 80;
  reason = reason.substr(0, reason.find_first_of("\r\n"));
  for (char& c : reason) {
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  }
  return reason.size() <= kMax ? reason : reason.substr(0, kMax) + "...";
}

// A face without corners or with a corner past the vertices: assimp 5.2's triangulation
// aborts the process on the first (ai_assert; tests/regressions/ply_face_without_vertices),
// and nothing of ours may read the second.
template <class Fail>
void check_faces(const aiScene& scene, const Fail& fail) {
  for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
    const aiMesh& mesh = *scene.mMeshes[i];
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices == 0) throw fail("face " + std::to_string(f) + " has no vertices");
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices) {
          throw fail("face " + std::to_string(f) + " names vertex " + std::to_string(face.mIndices[k]) + " of " +
                     std::to_string(mesh.mNumVertices));
        }
      }
    }
  }
}

// Every triangle as one mesh of material m, corners joined by exact position: formats keep
// corners apart where normals or UVs differ, which would open a closed surface along its hard
// edges. Corners that coincide leave a degenerate triangle out.
template <class Fail>
tracker::SurfaceMesh welded(const std::vector<Vec3>& positions, const std::vector<std::array<int, 3>>& triangles,
                            tracker::MaterialId m, const Fail& fail) {
  tracker::SurfaceMesh out;
  std::map<std::array<double, 3>, int> index_of;
  std::vector<int> index(positions.size());
  for (size_t v = 0; v < positions.size(); ++v) {
    const Vec3& p = positions[v];
    if (!p.allFinite()) throw fail("vertex " + std::to_string(v) + " is not finite");  // the tracker would carry the NaN on
    auto [it, inserted] = index_of.try_emplace({p.x(), p.y(), p.z()}, out.vertex_count());
    if (inserted) out.add_vertex(p, m);
    index[v] = it->second;
  }
  for (const auto& t : triangles) {
    const int a = index[t[0]], b = index[t[1]], c = index[t[2]];
    if (a == b || b == c || a == c) continue;
    out.add_triangle(a, b, c, m);
  }
  return out;
}

std::string file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) throw InputError(echo_path(file.string()) + ": cannot read mesh file");
  return bytes;
}

// Everything else assimp reads (OBJ, STL, glTF, ...), as positions and triangles.
template <class Fail>
void read_with_assimp(const std::filesystem::path& file, const Fail& fail, std::vector<Vec3>& positions,
                      std::vector<std::array<int, 3>>& triangles) {
  // Read and validate first, screen what assimp's own steps assume, and only then run them.
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_ValidateDataStructure);
  if (!scene) throw fail(importer.GetErrorString());
  check_faces(*scene, fail);
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_PreTransformVertices | aiProcess_FindDegenerates |
                                       aiProcess_SortByPType);
  if (!scene) throw fail(importer.GetErrorString());
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* mesh = scene->mMeshes[i];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int base = static_cast<int>(positions.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      positions.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      triangles.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                           base + static_cast<int>(face.mIndices[2])});
    }
  }
}

}  // namespace

tracker::SurfaceMesh load_mesh_file(const std::filesystem::path& file, tracker::MaterialId m) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(echo_path(file.string()) + ": mesh file not found");
  }
  const auto fail = [&](const std::string& reason) {
    return InputError(echo_path(file.string()) + ": cannot load mesh: " + short_reason(reason));
  };
  std::vector<Vec3> positions;
  std::vector<std::array<int, 3>> triangles;
  // A file named .ply, or that begins as PLY whatever its name, goes to our own reader
  // (pipeline/ply_reader): assimp would pick its PLY importer for either.
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::ifstream probe(file, std::ios::binary);
  char magic[3] = {};
  probe.read(magic, 3);
  if (ext == ".ply" || (probe.gcount() == 3 && std::string_view(magic, 3) == "ply")) {
    try {
      PlyMesh ply = read_ply(file_bytes(file));
      positions = std::move(ply.positions);
      triangles = std::move(ply.triangles);
    } catch (const PlyError& e) {
      throw fail(e.what());
    }
  } else {
    read_with_assimp(file, fail, positions, triangles);
  }
  tracker::SurfaceMesh out = welded(positions, triangles, m, fail);
  if (out.triangle_count() == 0) throw InputError(echo_path(file.string()) + ": mesh file has no triangles");
  return out;
}

std::vector<std::uint8_t> encode_ply(const tracker::MaterialMesh& mesh) {
  ExportMesh e;
  e.positions = mesh.positions;
  e.triangles = mesh.triangles;
  return encode_ply(e);
}

}  // namespace meniscus::pipeline
