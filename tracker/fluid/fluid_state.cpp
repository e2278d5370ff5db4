// The fluid's state as bytes, for checkpoints (issue "Long runs"): what the next step reads
// of the last one. Loading checks the layout against this solver's grid.
#include <array>
#include <stdexcept>
#include <vector>

#include "base/binary_stream.hpp"
#include "tracker/fluid/fluid_solver.hpp"
#include "tracker/fluid/volume_control.hpp"

namespace meniscus::fluid {

void FluidSolver::save_state(BinaryWriter& out) const {
  out.put(vel_.layout.blocks());
  out.put_vector(vel_.layout.stored_blocks());
  for (const auto& component : vel_.u) out.put_vector(component);
  out.put_vector(pressure_);
}

void FluidSolver::load_state(BinaryReader& in) {
  BlockLayout layout(grid_);
  if (in.get<Ijk>() != layout.blocks()) throw std::runtime_error("fluid state: another block lattice");
  std::vector<std::uint8_t> stored(layout.block_count(), 0);
  int previous = -1;
  for (int b : in.get_vector<int>()) {
    if (b <= previous || b >= layout.block_count()) throw std::runtime_error("fluid state: bad block list");
    stored[b] = 1;
    previous = b;
  }
  layout.assign(stored);
  std::array<std::vector<double>, 3> u;
  for (auto& component : u) component = in.get_vector<double>();
  std::vector<double> pressure = in.get_vector<double>();
  for (const std::vector<double>* f : {&u[0], &u[1], &u[2], &pressure}) {
    if (f->size() != layout.value_count()) throw std::runtime_error("fluid state: a field does not fit its blocks");
  }
  vel_.layout = std::move(layout);
  vel_.u = std::move(u);
  pressure_ = std::move(pressure);
}

void VolumeControl::save_state(BinaryWriter& out) const {
  out.put_map(target_);
  out.put_map(integral_);
}

void VolumeControl::load_state(BinaryReader& in) {
  target_ = in.get_map<tracker::MaterialId, double>();
  integral_ = in.get_map<tracker::MaterialId, double>();
}

}  // namespace meniscus::fluid
