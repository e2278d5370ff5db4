// Per-material volumes in one sweep over S's triangles, and their changes booked per stage.
#include "tracker/volume_ledger.hpp"

#include <tbb/parallel_for.h>

namespace meniscus::tracker {

std::map<MaterialId, double> material_volumes(const SurfaceMesh& mesh) {
  // Eq. 1 as enclosed_volume sums it, relative to each material's first vertex (small
  // products for bodies far from the origin), in triangle order.
  std::map<MaterialId, std::pair<Vec3, double>> sums;
  const auto& p = mesh.positions();
  for (const Triangle& t : mesh.triangles()) {
    auto [it, fresh] = sums.try_emplace(t.material, p[t.v[0]], 0.0);
    const Vec3& o = it->second.first;
    it->second.second += (p[t.v[0]] - o).cross(p[t.v[1]] - o).dot(p[t.v[2]] - o);
  }
  std::map<MaterialId, double> out;
  for (const auto& [m, s] : sums) out[m] = s.second / 6.0;
  return out;
}

std::vector<std::pair<std::string, double>> StageVolumes::fields() const {
  return {{"advection", advection}, {"topology", topology}, {"quality", quality}, {"cleanup", cleanup},
          {"conversion", conversion}, {"sampled_flux", sampled_flux}, {"rupture", rupture},
          {"restoration", restoration}};
}

StageVolumes& StageVolumes::operator+=(const StageVolumes& o) {
  advection += o.advection, topology += o.topology, quality += o.quality, cleanup += o.cleanup;
  conversion += o.conversion, rupture += o.rupture, restoration += o.restoration, sampled_flux += o.sampled_flux;
  return *this;
}

namespace {

double& stage_of(StageVolumes& s, VolumeStage stage) {
  switch (stage) {
    case VolumeStage::advection: return s.advection;
    case VolumeStage::topology: return s.topology;
    case VolumeStage::quality: return s.quality;
    case VolumeStage::cleanup: return s.cleanup;
    case VolumeStage::conversion: return s.conversion;
    case VolumeStage::rupture: return s.rupture;
    case VolumeStage::restoration: break;
  }
  return s.restoration;
}

}  // namespace

void VolumeLedger::rebook(MaterialId m, double change, VolumeStage from, VolumeStage to) {
  StageVolumes& s = booked_[m];
  stage_of(s, from) -= change;
  stage_of(s, to) += change;
}

std::map<MaterialId, double> VolumeLedger::liquids(const SurfaceMesh& mesh) {
  std::map<MaterialId, double> v = material_volumes(mesh);
  std::erase_if(v, [](const auto& mv) { return is_region_surface(mv.first); });  // the RLS holds them
  return v;
}

void VolumeLedger::record(VolumeStage stage, const SurfaceMesh& now) {
  std::map<MaterialId, double> volumes = liquids(now);
  auto book = [&](MaterialId m, double change) { stage_of(booked_[m], stage) += change; };
  for (const auto& [m, v] : volumes) {
    const auto it = last_.find(m);
    book(m, v - (it == last_.end() ? 0.0 : it->second));
  }
  for (const auto& [m, v] : last_) {
    if (!volumes.count(m)) book(m, -v);  // the material's mesh is gone
  }
  last_ = std::move(volumes);
}

void VolumeLedger::record_flux(const SurfaceMesh& mesh, const VelocityField& u, double t, double dt) {
  // Midpoint rule per triangle; n A is half the cross product (outward for CCW triangles).
  const auto& p = mesh.positions();
  const auto& tris = mesh.triangles();
  std::vector<double> flux(tris.size());
  tbb::parallel_for(size_t(0), tris.size(), [&](size_t i) {
    const Triangle& tr = tris[i];
    const Vec3 a = p[tr.v[0]], b = p[tr.v[1]], c = p[tr.v[2]];
    flux[i] = 0.5 * (b - a).cross(c - a).dot(u.at((a + b + c) / 3.0, t));
  });
  for (size_t i = 0; i < tris.size(); ++i) booked_[tris[i].material].sampled_flux += dt * flux[i];
}

}  // namespace meniscus::tracker
