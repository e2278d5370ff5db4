// Crossings between two materials' surfaces (tracker/crossing_materials): a lens where two
// liquids pass through each other between the 2h lattice's nodes and edges is found and
// remeshed away; contacts and separate bodies are not crossings.
#include <gtest/gtest.h>

#include "tracker/cell_test.hpp"
#include "tracker/crossing_materials.hpp"
#include "tracker/mesh_overlap.hpp"
#include "tracker/mesh_validate.hpp"
#include "tracker/primitive_meshes.hpp"
#include "tracker/topology_pass.hpp"

namespace meniscus::tracker {
namespace {

constexpr double kH = 1.0 / 32;  // the 2h lattice has its nodes on multiples of 1/16
constexpr MaterialId kWater = kFirstLiquid, kOil = kFirstLiquid + 1;

Aabb unit() {
  Aabb b;
  b.extend(Vec3::Zero());
  b.extend(Vec3::Ones());
  return b;
}

// Two spheres of radius 0.1 pressed 0.008 into each other: a lens 0.008 thick and about 0.056
// across, centred between the lattice's nodes in every direction, so that no 2h node lies in it
// and no 2h edge passes through it.
SurfaceMesh pressed_spheres(double overlap) {
  const Vec3 lens(0.5 + 1.0 / 32, 0.5 + 1.0 / 32, 0.5 + 1.0 / 32);
  const double r = 0.1;
  SurfaceMesh s = make_icosphere(lens - Vec3(r - 0.5 * overlap, 0, 0), r, 0.2 * kH, kWater);
  s.append(make_icosphere(lens + Vec3(r - 0.5 * overlap, 0, 0), r, 0.2 * kH, kOil));
  return s;
}

// The same with the oil's vertices no mirror image of the water's (crossings not edge on edge).
SurfaceMesh pressed_spheres_shifted(double overlap) {
  SurfaceMesh s = pressed_spheres(overlap);
  for (int v = 0; v < s.vertex_count(); ++v) {
    if (s.vertex_materials()[v] == kOil) s.mutable_positions()[v] += Vec3(0, 0.0011, 0.0007);
  }
  return s;
}

TEST(CrossingMaterials, FindsALensTheCellTestCannotSee) {
  const SurfaceMesh s = pressed_spheres(0.008);
  Srg g(unit(), kH);
  g.refine(mesh_band_levels(s, g, 3.0, {}));
  EXPECT_TRUE(cell_test(g, voxelize(s, g)).complex_cells.empty()) << "the lens lies between the 2h nodes and edges";
  EXPECT_GT(measure_overlap(s, unit(), kH, kH / 10).deep, 0) << "the measuring grid at h/2 sees it";
  const MarkedCells lattice(Vec3::Zero(), 2 * kH);
  for (const SurfaceMesh& m : {s, pressed_spheres_shifted(0.008)}) {
    const std::vector<Ijk> cells = crossing_material_cells(m, lattice);
    ASSERT_FALSE(cells.empty());
    for (const Ijk& c : cells) EXPECT_EQ(c, (Ijk{8, 8, 8})) << "only the lens's cell";
  }
}

TEST(CrossingMaterials, ThePassRemeshesTheLensAway) {
  for (const bool mark : {false, true}) {
    SurfaceMesh s = pressed_spheres(0.008);
    TopologyOptions options;
    options.mark_crossings = mark;
    TopologyMemory memory;
    const TopologyStats stats = resolve_topology(s, kH, options, {}, memory, nullptr, nullptr);
    ASSERT_TRUE(validate(s).ok()) << validate(s).first_defect();
    const MeshOverlap after = measure_overlap(s, unit(), kH, kH / 10);
    if (mark) {
      EXPECT_GT(stats.crossing_cells, 0);
      EXPECT_GT(stats.remesh.cells, 0);
      EXPECT_EQ(after.deep, 0) << "the lens is gone";
      EXPECT_TRUE(crossing_material_cells(s, MarkedCells(Vec3::Zero(), 2 * kH)).empty());
    } else {
      EXPECT_EQ(stats.remesh.cells, 0) << "without the crossings nothing is marked";
      EXPECT_GT(after.deep, 0);
    }
  }
}

TEST(CrossingMaterials, ContactsAndSeparateBodiesAreNoCrossings) {
  const MarkedCells lattice(Vec3::Zero(), 2 * kH);
  // Two boxes sharing a face: each keeps its own copy of the contact, vertex on vertex.
  SurfaceMesh contact = make_box({0.2, 0.3, 0.3}, {0.5, 0.7, 0.7}, kH, kWater);
  contact.append(make_box({0.5, 0.3, 0.3}, {0.8, 0.7, 0.7}, kH, kOil));
  EXPECT_TRUE(crossing_material_cells(contact, lattice).empty());
  EXPECT_TRUE(crossing_material_cells(pressed_spheres(-0.01), lattice).empty()) << "apart";
  // One material overlapping itself is the cell test's (a merge), not a crossing.
  SurfaceMesh same = make_icosphere({0.4, 0.5, 0.5}, 0.1, 0.2 * kH, kWater);
  same.append(make_icosphere({0.5, 0.5, 0.5}, 0.1, 0.2 * kH, kWater));
  EXPECT_TRUE(crossing_material_cells(same, lattice).empty());
}

}  // namespace
}  // namespace meniscus::tracker
