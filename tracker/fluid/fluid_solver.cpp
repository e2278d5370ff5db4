// One fluid substep: re-fit the sparse blocks to the liquids, advect, add forces, project,
// extrapolate into the stored ring.
#include "tracker/fluid/fluid_solver.hpp"


#include <tbb/parallel_for.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

#include "base/check.hpp"
#include "tracker/fluid/extrapolate_faces.hpp"
#include "tracker/fluid/wall_slip.hpp"
#include "base/stopwatch.hpp"

namespace meniscus::fluid {
namespace {

// Box dilation of block flags by r blocks.
std::vector<std::uint8_t> dilate(const BlockLayout& L, const std::vector<std::uint8_t>& in, int r) {
  if (r <= 0) return in;
  const Ijk B = L.blocks();
  std::vector<std::uint8_t> out(in.size(), 0);
  for (int b = 0; b < L.block_count(); ++b) {
    if (!in[b]) continue;
    const Ijk c = L.block_coord(b);
    for (int k = std::max(0, c[2] - r); k <= std::min(B[2] - 1, c[2] + r); ++k) {
      for (int j = std::max(0, c[1] - r); j <= std::min(B[1] - 1, c[1] + r); ++j) {
        for (int i = std::max(0, c[0] - r); i <= std::min(B[0] - 1, c[0] + r); ++i) out[L.block_index(i, j, k)] = 1;
      }
    }
  }
  return out;
}

}  // namespace

FluidSolver::FluidSolver(const CellGrid& grid, std::vector<double> density, SolidFractions solids, FluidOptions options)
    : grid_(grid), density_(std::move(density)), solids_(std::move(solids)), options_(std::move(options)) {
  MENISCUS_CHECK(density_.size() > size_t(tracker::kAir), "densities for air and the liquids");
  for (size_t m = tracker::kAir; m < density_.size(); ++m) MENISCUS_CHECK(density_[m] > 0, "densities must be positive");
  vel_.layout = BlockLayout(grid_);
  for (auto& c : vel_.u) c.clear();
}

void FluidSolver::update_layout(const tracker::CellMaterials& m) {
  MENISCUS_CHECK(m.grid.n == grid_.n, "cell materials of another grid");
  BlockLayout next(grid_);
  const int nb = next.block_count();
  const auto block_of = [&](int i, int j, int k) {
    return next.block_index(i >> BlockLayout::kShift, j >> BlockLayout::kShift, k >> BlockLayout::kShift);
  };
  std::vector<std::uint8_t> liquid(nb, 0), has_cells(nb, 0);
  for (int k = 0; k < grid_.n[2]; ++k) {
    for (int j = 0; j < grid_.n[1]; ++j) {
      for (int i = 0; i < grid_.n[0]; ++i) {
        const int b = block_of(i, j, k);
        has_cells[b] = 1;
        if (m.material[grid_.index(i, j, k)] >= tracker::kFirstLiquid) liquid[b] = 1;
      }
    }
  }
  const std::vector<std::uint8_t> near = dilate(next, liquid, options_.band_blocks);
  core_.assign(nb, 0);
  if (!solids_.open_top()) {
    core_ = has_cells;  // a closed box: all its air is trapped, all of it is a phase
  } else {
    // Far air: blocks away from the liquids that connect to the open top through such blocks.
    std::vector<std::uint8_t> far(nb, 0);
    std::vector<int> stack;
    const int top = (grid_.n[1] - 1) >> BlockLayout::kShift;
    for (int b = 0; b < nb; ++b) {
      if (has_cells[b] && !near[b] && next.block_coord(b)[1] == top) far[b] = 1, stack.push_back(b);
    }
    while (!stack.empty()) {
      const Ijk c = next.block_coord(stack.back());
      stack.pop_back();
      for (int a = 0; a < 3; ++a) {
        for (int s = -1; s <= 1; s += 2) {
          Ijk d = c;
          d[a] += s;
          if (d[a] < 0 || d[a] >= next.blocks()[a]) continue;
          const int q = next.block_index(d[0], d[1], d[2]);
          if (far[q] || near[q] || !has_cells[q]) continue;
          far[q] = 1;
          stack.push_back(q);
        }
      }
    }
    for (int b = 0; b < nb; ++b) core_[b] = has_cells[b] && !far[b];
  }
  next.assign(dilate(next, core_, 1));
  for (int a = 0; a < 3; ++a) vel_.u[a] = next.remap(vel_.layout, vel_.u[a]);
  pressure_ = next.remap(vel_.layout, pressure_);
  vel_.layout = std::move(next);
  stats_.stored_blocks = vel_.layout.stored_count();
  stats_.core_blocks = static_cast<int>(std::count(core_.begin(), core_.end(), 1));
}

void FluidSolver::apply_forces(double t, double dt) {
  std::vector<const ForceField*> active;
  for (const auto& f : options_.forces) {
    if (t >= f.start && t < f.end) active.push_back(&f);
  }
  const BlockLayout& L = vel_.layout;
  const Vec3 gravity = t >= options_.gravity_start ? options_.gravity : Vec3::Zero();
  tbb::parallel_for(0, L.stored_count(), [&](int s) {
    for (long o = long(s) * BlockLayout::kCells; o < long(s + 1) * BlockLayout::kCells; ++o) {
      const Ijk p = L.point(o);
      for (int a = 0; a < 3; ++a) {
        double acc = gravity[a];
        if (!active.empty()) {
          const Vec3 x = vel_.face_position(a, p);
          for (const ForceField* f : active) acc += f->strength * f->axis.normalized().cross(x - f->center)[a];
        }
        vel_.u[a][o] += dt * acc;
      }
    }
  });
}

void FluidSolver::extrapolate(const std::array<std::vector<std::uint8_t>, 3>& valid_in) {
  std::array<std::vector<std::uint8_t>, 3> valid = valid_in;
  extrapolate_faces(vel_, valid, options_.extrapolation_layers, [&](int a, const Ijk& p) {
    // Closed faces inside the containers' walls take values too when the walls slip
    // (constrain_to_walls keeps their tangential part); the domain's own walls stay 0.
    const bool wall_face = options_.slip_walls && p[a] > 0 && p[a] < grid_.n[a];
    return solids_.open(a, p[0], p[1], p[2]) > 0 || wall_face;
  });
  for (int a = 0; a < 3; ++a) {
    for (size_t o = 0; o < vel_.u[a].size(); ++o) {
      if (!valid[a][o]) vel_.u[a][o] = 0.0;
    }
  }
}

void FluidSolver::step(const tracker::CellMaterials& materials_in, double t, double dt,
                       const std::vector<double>& target_divergence) {
  MENISCUS_CHECK(dt > 0 && std::isfinite(dt), "fluid step needs a positive dt");
  const FluidMaterials phases = fluid_materials(materials_in, solids_, options_.materials);
  const tracker::CellMaterials& materials = phases.cells;
  stats_.gap_cells = phases.gap_cells;
  stats_.sliver_cells = phases.sliver_cells;
  update_layout(materials);
  Stopwatch watch;
  stats_.clamped = advect_velocity(vel_, dt, options_.advection);
  stats_.seconds_advect = watch.lap();
  apply_forces(t, dt);
  stats_.seconds_forces = watch.lap();
  ProjectionInput in;
  in.materials = &materials;
  in.density = &density_;
  in.solids = &solids_;
  in.core = &core_;
  in.gravity = t >= options_.gravity_start ? options_.gravity : Vec3::Zero();
  if (!target_divergence.empty()) in.target_divergence = &target_divergence;
  std::array<std::vector<std::uint8_t>, 3> valid;
  stats_.projection = project(vel_, pressure_, in, dt, options_.pressure, &valid);
  if (options_.extrapolate_slivers) invalidate_sliver_faces(valid);
  extrapolate(valid);
  if (options_.slip_walls) stats_.wall_faces = constrain_to_walls(vel_, solids_, valid);
  if (options_.surface_layers > 0) surface_ = surface_velocity(vel_, materials, solids_, options_.surface_layers);
  stats_.seconds_project = watch.lap();
}

// Faces of cells whose centre is inside a solid carry little flux and are loosely held by the
// projection; what they hold would be advected into the open cells next step and read by the
// tracker's vertices by the wall. They take their open neighbours' velocity instead.
void FluidSolver::invalidate_sliver_faces(std::array<std::vector<std::uint8_t>, 3>& valid) const {
  if (!solids_.has_solids()) return;
  const BlockLayout& L = vel_.layout;
  for (int a = 0; a < 3; ++a) {
    tbb::parallel_for(0, L.stored_count(), [&](int s) {
      for (long o = long(s) * BlockLayout::kCells; o < long(s + 1) * BlockLayout::kCells; ++o) {
        if (!valid[a][o]) continue;
        const Ijk p = L.point(o);
        Ijk d = p;
        --d[a];
        if (solids_.center_in_solid(p[0], p[1], p[2]) || solids_.center_in_solid(d[0], d[1], d[2])) valid[a][o] = 0;
      }
    });
  }
}

double FluidSolver::max_speed() const {
  double s2 = 0;
  for (int a = 0; a < 3; ++a) {
    double m = 0;
    for (double v : vel_.u[a]) m = std::max(m, std::abs(v));
    s2 += m * m;
  }
  return std::sqrt(s2);
}

double FluidSolver::max_liquid_speed(const tracker::CellMaterials& materials) const {
  MENISCUS_CHECK(materials.grid.n == grid_.n, "materials of another grid");
  const BlockLayout& L = vel_.layout;
  double s2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double m = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, L.stored_count()), 0.0,
        [&](const tbb::blocked_range<int>& r, double best) {
          for (int s = r.begin(); s < r.end(); ++s) {
            for (long o = long(s) * BlockLayout::kCells; o < long(s + 1) * BlockLayout::kCells; ++o) {
              const double v = std::abs(vel_.u[a][o]);
              if (v <= best) continue;
              const Ijk p = L.point(o);
              Ijk d = p;
              --d[a];
              if (materials.liquid(p) || materials.liquid(d)) best = v;
            }
          }
          return best;
        },
        [](double x, double y) { return std::max(x, y); });
    s2 += m * m;
  }
  return std::sqrt(s2);
}

double FluidSolver::stable_dt(double speed) const {
  const double reach = options_.cfl * grid_.dx;
  double accel = options_.gravity.norm();
  for (const auto& f : options_.forces) {
    // |strength| times the largest lever arm within the domain.
    const Vec3 lo = grid_.first_center, hi = grid_.center(grid_.n[0] - 1, grid_.n[1] - 1, grid_.n[2] - 1);
    const Vec3 arm = (f.center - lo).cwiseAbs().cwiseMax((f.center - hi).cwiseAbs());
    accel += std::abs(f.strength) * arm.norm();
  }
  return reach / (speed + std::sqrt(reach * accel) + 1e-12);
}

double FluidSolver::cfl_speed(const tracker::CellMaterials& materials) const {
  const bool air_counts = options_.cfl_air || options_.surface_layers == 0;
  return air_counts ? max_speed() : max_liquid_speed(materials);
}

size_t FluidSolver::memory_bytes() const {
  return (3 + 1) * vel_.layout.value_count() * sizeof(double) + vel_.layout.block_count() * (sizeof(int) + 1);
}

size_t FluidSolver::memory_bytes_dense(const tracker::CellMaterials& m) const {
  return m.material.size() * sizeof(tracker::MaterialId) + 3 * m.crossing[0].size() * sizeof(float) +
         solids_.memory_bytes();
}

}  // namespace meniscus::fluid
