// Block table of the sparse fluid grid.
#include "tracker/fluid/block_layout.hpp"

#include <algorithm>

#include "base/check.hpp"

namespace meniscus::fluid {

BlockLayout::BlockLayout(const CellGrid& grid) : grid_(grid) {
  for (int a = 0; a < 3; ++a) {
    span_[a] = grid.n[a] + 1;
    blocks_[a] = (span_[a] + kSize - 1) / kSize;
  }
  slot_.assign(block_count(), -1);
}

void BlockLayout::assign(const std::vector<std::uint8_t>& stored) {
  MENISCUS_CHECK(static_cast<int>(stored.size()) == block_count(), "one flag per block");
  stored_.clear();
  std::fill(slot_.begin(), slot_.end(), -1);
  for (int b = 0; b < block_count(); ++b) {
    if (!stored[b]) continue;
    slot_[b] = static_cast<int>(stored_.size());
    stored_.push_back(b);
  }
}

std::vector<double> BlockLayout::remap(const BlockLayout& from, const std::vector<double>& field, double fill) const {
  std::vector<double> out(value_count(), fill);
  for (int s = 0; s < stored_count(); ++s) {
    const int old = from.slot_.empty() ? -1 : from.slot_[stored_[s]];
    if (old < 0) continue;
    std::copy_n(field.begin() + long(old) * kCells, kCells, out.begin() + long(s) * kCells);
  }
  return out;
}

}  // namespace meniscus::fluid
