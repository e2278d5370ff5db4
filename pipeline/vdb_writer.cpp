// Level sets from the closed meshes by OpenVDB's mesh-to-volume (its sign comes from the
// mesh's closed surface, not its orientation), the velocity at the bands' voxel centres.
#include "pipeline/vdb_writer.hpp"

#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/ValueTransformer.h>

#include <sstream>

namespace meniscus::pipeline {

std::string encode_vdb(const std::vector<ExportMesh>& meshes, const VdbOptions& options,
                       const tracker::VelocityField* u, double t) {
  openvdb::initialize();
  const auto xform = openvdb::math::Transform::createLinearTransform(options.voxel);
  openvdb::GridPtrVec grids;
  openvdb::Vec3SGrid::Ptr velocity;
  if (u) {
    velocity = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
    velocity->setName("velocity");
    velocity->setTransform(xform->copy());
    velocity->setVectorType(openvdb::VEC_CONTRAVARIANT_RELATIVE);
  }
  for (const auto& m : meshes) {
    std::vector<openvdb::Vec3s> points;
    points.reserve(m.positions.size());
    for (const auto& p : m.positions) points.emplace_back(float(p.x()), float(p.y()), float(p.z()));
    std::vector<openvdb::Vec3I> triangles;
    triangles.reserve(m.triangles.size());
    for (const auto& tri : m.triangles) triangles.emplace_back(tri[0], tri[1], tri[2]);
    auto sdf = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, points, triangles,
                                                                  static_cast<float>(options.half_width));
    sdf->setName(m.name);
    if (velocity) velocity->topologyUnion(*sdf);
    grids.push_back(sdf);
  }
  if (velocity) {
    const UpAxis up = options.up_axis;
    openvdb::tools::foreach(velocity->beginValueOn(), [&](const openvdb::Vec3SGrid::ValueOnIter& it) {
      const openvdb::Vec3d w = velocity->indexToWorld(it.getCoord());
      const Vec3 v = to_up_axis(u->at(from_up_axis(Vec3(w.x(), w.y(), w.z()), up), t), up);
      it.setValue(openvdb::Vec3s(float(v.x()), float(v.y()), float(v.z())));
    });
    grids.push_back(velocity);
  }
  std::ostringstream os(std::ios::binary);
  openvdb::io::Stream(os).write(grids);
  return std::move(os).str();
}

}  // namespace meniscus::pipeline
