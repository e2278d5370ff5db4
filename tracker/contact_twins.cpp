// Twins of the contact-interface copies, found once by exact position.
#include "tracker/contact_twins.hpp"

#include <map>
#include <tuple>

namespace meniscus::tracker {

ContactTwins::ContactTwins(std::span<const Vec3> positions, std::span<const MaterialId> materials)
    : twin_(positions.size(), kNone) {
  std::map<std::tuple<double, double, double>, std::vector<int>> at;
  for (int v = 0; v < static_cast<int>(positions.size()); ++v) {
    at[{positions[v].x(), positions[v].y(), positions[v].z()}].push_back(v);
  }
  for (const auto& [key, vs] : at) {
    if (vs.size() == 2 && materials[vs[0]] != materials[vs[1]]) {
      pair(vs[0], vs[1]);
    } else if (vs.size() >= 2) {
      for (int v : vs) twin_[v] = kLocked;
    }
  }
}

ContactTwins::EdgePlan ContactTwins::plan(int a, int b) const {
  EdgePlan p;
  p.ta = twin_[a], p.tb = twin_[b];
  p.refused = p.ta == kLocked || p.tb == kLocked;
  p.mirrored = p.ta >= 0 && p.tb >= 0;
  return p;
}

}  // namespace meniscus::tracker
