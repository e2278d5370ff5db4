// A uniform bin grid over triangles for nearest-triangle queries within a radius (d_S at grid
// nodes near the surface, RLS redistancing).
#pragma once

#include <array>
#include <functional>
#include <span>
#include <vector>

#include "base/vec.hpp"

namespace meniscus::tracker {

class TriangleGrid {
 public:
  /// Bins every triangle into the cells of edge `cell` that its bounding box touches.
  TriangleGrid(std::span<const Vec3> positions, std::span<const std::array<int, 3>> triangles, double cell);

  /// Distance from p to the nearest triangle, if one lies within `radius`; otherwise `radius`.
  double distance(const Vec3& p, double radius) const;

  struct Nearest {
    int triangle = -1;  ///< -1: none within the radius
    Vec3 point = Vec3::Zero();
    double distance = 0.0;
  };
  /// The nearest triangle within `radius` of p and its closest point.
  Nearest nearest(const Vec3& p, double radius) const;
  /// The triangles binned within `radius` of p (by their bounding boxes when binned), each once.
  std::vector<int> near(const Vec3& p, double radius) const;
  /// The same, only the triangles `keep` accepts (asked before the repeats are merged).
  std::vector<int> near(const Vec3& p, double radius, const std::function<bool(int)>& keep) const;
  /// The triangles binned in the bins the segment a-b passes through (3D DDA), each once: every
  /// triangle the segment hits, for far fewer candidates than a ball around it holds.
  std::vector<int> along(const Vec3& a, const Vec3& b) const;

 private:
  // Calls f(triangle index) for every triangle binned within `radius` of p (a triangle may repeat).
  template <typename F>
  void for_each_near(const Vec3& p, double radius, F&& f) const;
  // The same, bins nearest p first, stopping once no unseen bin is nearer than `best` (which f
  // lowers as it goes).
  template <typename F>
  void for_each_nearest_first(const Vec3& p, double radius, const double& best, F&& f) const;

  std::span<const Vec3> positions_;
  std::span<const std::array<int, 3>> triangles_;
  double cell_;
  Vec3 origin_;
  std::array<int, 3> dims_{0, 0, 0};
  std::vector<int> start_;  // CSR: triangles of bin b are items_[start_[b] .. start_[b+1])
  std::vector<int> items_;
};

}  // namespace meniscus::tracker
