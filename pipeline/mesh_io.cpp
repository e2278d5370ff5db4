// assimp import of body meshes and PLY export of material meshes.
#include "pipeline/mesh_io.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <system_error>

#include "pipeline/input_error.hpp"

namespace meniscus::pipeline {

namespace {

// assimp 5.2's PLY reader never returns from a header without "end_header" (it loops and
// allocates until memory runs out: tests/regressions/ply_without_end_header.bad.json), so
// a file that says it is PLY must show the end of its header first.
void check_ply_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || !line.starts_with("ply")) return;  // not PLY: assimp decides
  constexpr int kMaxHeaderLines = 10000;
  for (int i = 0; i < kMaxHeaderLines && std::getline(in, line); ++i) {
    // assimp ends the header only at the bare word: "end_header00" looped as well.
    const auto end = line.find_last_not_of(" \t\r");
    if (end != std::string::npos && line.compare(0, end + 1, "end_header") == 0) return;
  }
  throw InputError(file.string() + ": cannot load mesh: PLY header without \"end_header\"");
}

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

}  // namespace

tracker::SurfaceMesh load_mesh_file(const std::filesystem::path& file, tracker::MaterialId m) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(file.string() + ": mesh file not found");
  }
  check_ply_header(file);
  const auto fail = [&](const std::string& reason) {
    return InputError(file.string() + ": cannot load mesh: " + short_reason(reason));
  };
  // Read and validate first, screen what assimp's own steps assume, and only then run them.
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_ValidateDataStructure);
  if (!scene) throw fail(importer.GetErrorString());
  check_faces(*scene, fail);
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_PreTransformVertices | aiProcess_FindDegenerates |
                                       aiProcess_SortByPType);
  if (!scene) throw fail(importer.GetErrorString());
  tracker::SurfaceMesh out;
  // Weld by exact position: assimp keeps corners apart where normals or UVs differ, which
  // would open a closed surface along its hard edges.
  std::map<std::array<ai_real, 3>, int> welded;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* mesh = scene->mMeshes[i];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    std::vector<int> index(mesh->mNumVertices);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw fail("vertex " + std::to_string(v) + " is not finite");  // the tracker would carry the NaN on
      }
      auto [it, inserted] = welded.try_emplace({p.x, p.y, p.z}, out.vertex_count());
      if (inserted) out.add_vertex({p.x, p.y, p.z}, m);
      index[v] = it->second;
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      const int a = index[face.mIndices[0]], b = index[face.mIndices[1]], c = index[face.mIndices[2]];
      if (a == b || b == c || a == c) continue;
      out.add_triangle(a, b, c, m);
    }
  }
  if (out.triangle_count() == 0) throw InputError(file.string() + ": mesh file has no triangles");
  return out;
}

std::vector<std::uint8_t> encode_ply(const tracker::MaterialMesh& mesh) {
  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mRootNode->mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial*[1]{new aiMaterial()};
  scene.mNumMeshes = 1;
  auto* m = new aiMesh();
  scene.mMeshes = new aiMesh*[1]{m};
  m->mMaterialIndex = 0;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = static_cast<unsigned>(mesh.positions.size());
  m->mVertices = new aiVector3D[m->mNumVertices];
  for (unsigned i = 0; i < m->mNumVertices; ++i) {
    const auto& p = mesh.positions[i];
    m->mVertices[i] = aiVector3D(static_cast<ai_real>(p.x()), static_cast<ai_real>(p.y()),
                                 static_cast<ai_real>(p.z()));
  }
  m->mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    m->mFaces[f].mNumIndices = 3;
    m->mFaces[f].mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) m->mFaces[f].mIndices[k] = static_cast<unsigned>(mesh.triangles[f][k]);
  }
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(&scene, "plyb");
  if (!blob) throw std::runtime_error(std::string("PLY export failed: ") + exporter.GetErrorString());
  const auto* data = static_cast<const std::uint8_t*>(blob->data);
  return std::vector<std::uint8_t>(data, data + blob->size);
}

}  // namespace meniscus::pipeline
