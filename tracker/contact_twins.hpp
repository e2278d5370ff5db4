// Contact-interface twins (paper §6.1, §7): where two liquids touch, each keeps its own copy
// of the contact, so a vertex of one copy has a twin at the same position in the other. An
// edge operation on a copy is applied to the twin copy too, or to neither.
#pragma once

#include <span>
#include <vector>

#include "tracker/surface_mesh.hpp"

namespace meniscus::tracker {

class ContactTwins {
 public:
  static constexpr int kNone = -1;    ///< not on a contact
  static constexpr int kLocked = -2;  ///< three or more coincident vertices (a triple line): never moved

  ContactTwins() = default;
  /// Twins by exact position: two coincident vertices of different materials.
  ContactTwins(std::span<const Vec3> positions, std::span<const MaterialId> materials);

  /// The twin of v, kNone or kLocked.
  int of(int v) const { return twin_[v]; }
  bool locked(int v) const { return twin_[v] == kLocked; }
  bool paired(int v) const { return twin_[v] >= 0; }
  /// A new vertex, without a twin.
  void add_vertex() { twin_.push_back(kNone); }
  void pair(int a, int b) { twin_[a] = b, twin_[b] = a; }

  /// What an operation on edge {a, b} must do about twins.
  struct EdgePlan {
    bool refused = false;   ///< an end is locked
    bool mirrored = false;  ///< both ends have twins: the twin edge {ta, tb} gets the same operation
    int ta = kNone, tb = kNone;
  };
  EdgePlan plan(int a, int b) const;

 private:
  std::vector<int> twin_;
};

}  // namespace meniscus::tracker
