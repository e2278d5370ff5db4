// RLS region rearrangement (paper §7): a flood fill that gives each connected piece of a
// region its own code, so that a region torn in two becomes two regions of the same material.
#pragma once

#include <vector>

#include "tracker/regional_level_set.hpp"

namespace meniscus::tracker {

/// Relabels the nodes of every disconnected piece beyond the first of each region with a new
/// code (same M_R and L_R). Returns how many regions were added; with `sources`, the code each
/// came from is appended there, in the order of their codes.
int rearrange_regions(RegionalLevelSet& rls, std::vector<int>* sources = nullptr);

}  // namespace meniscus::tracker
