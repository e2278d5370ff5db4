// Disjoint sets over 0..n-1 with path halving: components of meshes, regions and grids.
// The only union-find of the project; roots do not depend on thread count (it is serial).
#pragma once

#include <algorithm>
#include <numeric>
#include <vector>

namespace meniscus {

class UnionFind {
 public:
  explicit UnionFind(int n = 0) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int size() const { return static_cast<int>(parent_.size()); }
  int find(int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  /// Joins the sets of a and b; the smaller root becomes the root of both, so roots do not
  /// depend on the order of the unions.
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }
  /// Per element, the root of its set.
  std::vector<int> roots() {
    std::vector<int> r(parent_.size());
    for (int i = 0; i < size(); ++i) r[i] = find(i);
    return r;
  }

 private:
  std::vector<int> parent_;
};

}  // namespace meniscus
