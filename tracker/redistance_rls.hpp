// Keeps the RLS distance d a distance inside the band (§3.3, §4): advection distorts it where
// the flow stretches. Every h-level node gets the exact distance to the contoured interfaces
// (the same marching-cubes surface that frames show), each region's interface then moved along
// the distance so that it keeps the volume it had; codes are not touched.
#pragma once

#include "tracker/regional_level_set.hpp"

namespace meniscus::tracker {

/// Recomputes d at every h-level node near an interface (out to beyond the band; farther nodes
/// are set to at least that distance), then restricts to the coarser levels.
void redistance_rls(RegionalLevelSet& rls);

}  // namespace meniscus::tracker
