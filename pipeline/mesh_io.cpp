// assimp import of body meshes and PLY export of material meshes.
#include "pipeline/mesh_io.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <cstring>
#include <map>
#include <system_error>

#include "pipeline/input_error.hpp"

namespace meniscus::pipeline {

tracker::SurfaceMesh load_mesh_file(const std::filesystem::path& file, tracker::MaterialId m) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(file.string() + ": mesh file not found");
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_PreTransformVertices | aiProcess_FindDegenerates |
                         aiProcess_SortByPType);
  if (!scene) throw InputError(file.string() + ": cannot load mesh: " + importer.GetErrorString());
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
