// Cell materials for the fluid solver: the material at every cell centre and the interface
// crossings between neighbouring centres, from meshes and from RLS regions.
#include <gtest/gtest.h>

#include <cmath>

#include "tracker/cell_materials.hpp"
#include "tracker/primitive_meshes.hpp"

namespace meniscus::tracker {
namespace {

CellGrid unit_grid(int n) { return CellGrid::covering(Aabb{Vec3::Zero(), Vec3::Ones()}, 1.0 / n); }

TEST(CellMaterials, SphereCellsAndCrossingsMatchTheAnalyticSphere) {
  const CellGrid g = unit_grid(32);
  const Vec3 c(0.5, 0.47, 0.52);
  const double r = 0.3;
  SurfaceMesh mesh = make_icosphere(c, r, 0.01, kFirstLiquid);
  const CellMaterials cm = CellMaterialSampler(g).sample(mesh, std::nullopt);
  int wrong = 0, checked = 0;
  double worst = 0;
  for (int k = 0; k < g.n[2]; ++k) {
    for (int j = 0; j < g.n[1]; ++j) {
      for (int i = 0; i < g.n[0]; ++i) {
        const Vec3 x = g.center(i, j, k);
        const double d = (x - c).norm() - r;
        const int cell = g.index(i, j, k);
        if (std::abs(d) > 0.01) wrong += cm.material[cell] != (d < 0 ? kFirstLiquid : kAir);
        if (i + 1 < g.n[0]) {
          const double d1 = (g.center(i + 1, j, k) - c).norm() - r;
          if ((d < 0) != (d1 < 0) && std::abs(d) > 0.01 && std::abs(d1) > 0.01) {
            // Exact crossing of the x segment with the sphere.
            const double dy = x[1] - c[1], dz = x[2] - c[2];
            const double half = std::sqrt(r * r - dy * dy - dz * dz);
            const double xc = d < 0 ? c[0] + half : c[0] - half;
            worst = std::max(worst, std::abs(cm.crossing[0][cell] - (xc - x[0]) / g.dx));
            ++checked;
          } else if (cm.material[cell] == cm.material[g.index(i + 1, j, k)]) {
            EXPECT_EQ(cm.crossing[0][cell], -1.0f);
          }
        }
      }
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(checked, 50);
  // The icosphere's chords lie inside the sphere by at most r (1 - cos(edge / 2r)) ~ 1e-4.
  EXPECT_LT(worst, 0.02);
}

TEST(CellMaterials, RlsRegionsOverrideTheMeshInsideThemselves) {
  const CellGrid g = unit_grid(24);
  SurfaceMesh mesh = make_box(Vec3(0.1, 0.1, 0.1), Vec3(0.9, 0.6, 0.9), 0.05, kFirstLiquid);
  RegionalLevelSet rls(Aabb{Vec3::Zero(), Vec3::Ones()}, 1.0 / 48);
  const int code = rls.add_region(kFirstLiquid + 1);
  const Vec3 c(0.5, 0.55, 0.5);
  rls.initialize({ImplicitRegion{code, [&](const Vec3& x) { return (x - c).norm() - 0.15; }}});
  const CellMaterials cm = CellMaterialSampler(g).sample(mesh, rls);
  int wrong = 0;
  for (int k = 0; k < g.n[2]; ++k) {
    for (int j = 0; j < g.n[1]; ++j) {
      for (int i = 0; i < g.n[0]; ++i) {
        const Vec3 x = g.center(i, j, k);
        const double d = (x - c).norm() - 0.15;
        if (std::abs(d) < 0.02) continue;
        const bool in_box = (x.array() > 0.1).all() && x[0] < 0.9 && x[1] < 0.6 && x[2] < 0.9;
        const MaterialId expect = d < 0 ? kFirstLiquid + 1 : in_box ? kFirstLiquid : kAir;
        wrong += cm.material[g.index(i, j, k)] != expect;
      }
    }
  }
  EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace meniscus::tracker
