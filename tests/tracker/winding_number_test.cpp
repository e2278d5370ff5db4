// Winding number separates inside from outside of closed meshes, inner shells included.
#include <gtest/gtest.h>

#include "tracker/primitive_meshes.hpp"
#include "tracker/winding_number.hpp"

namespace meniscus::tracker {
namespace {

TEST(WindingNumber, InsideOutsideAndHollow) {
  SurfaceMesh s = make_icosphere(Vec3::Zero(), 1.0, 0.2, kFirstLiquid);
  s.append(make_icosphere(Vec3::Zero(), 0.5, 0.2, kFirstLiquid), true);
  const MaterialMesh m = s.material_mesh(kFirstLiquid);
  EXPECT_NEAR(winding_number(m.positions, m.triangles, Vec3(0.75, 0, 0)), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(m.positions, m.triangles, Vec3(0.1, 0.1, 0)), 0.0, 1e-9);
  EXPECT_NEAR(winding_number(m.positions, m.triangles, Vec3(2, 0.3, 0)), 0.0, 1e-9);
}

}  // namespace
}  // namespace meniscus::tracker
