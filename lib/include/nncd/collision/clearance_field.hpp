#pragma once
// Lower bounds on the distance from any point of space to a fixed triangle
// set, read off a grid: the exact distance from each grid vertex to the
// triangles (capped), minus the distance to that vertex (the distance to a
// set is 1-Lipschitz). A robot whose bounding spheres all clear the field is
// free of the world without a single triangle test; the bound is never
// larger than the true distance, so the answer is the narrow phase's.

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "nncd/collision/mesh.hpp"

namespace nncd {

class ClearanceField {
 public:
  /// An empty field: lower_bound() is 0 everywhere (nothing is cleared).
  ClearanceField() = default;

  /// Samples the distance to `world` on a grid over `region` with about
  /// `cells` cells along its longest side; distances are exact up to `cap`
  /// and recorded as `cap` beyond it (still a lower bound). A world with no
  /// triangles gives +infinity everywhere.
  ClearanceField(const TriangleMesh& world, const Eigen::AlignedBox3d& region, int cells, double cap);

  /// A number <= the distance from `p` to the nearest triangle.
  double lower_bound(const Vec3& p) const {
    if (empty_world_) return kFar;
    if (values_.empty()) return 0.0;
    int idx[3];
    double gap2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double u = (p[a] - origin_[a]) * inv_spacing_;
      int i = static_cast<int>(u + 0.5);  // nearest vertex; clamped below
      i = i < 0 ? 0 : (i >= dims_[a] ? dims_[a] - 1 : i);
      if (!(u > -1e9 && u < 1e9)) i = 0;  // NaN or far away: any vertex is a valid anchor
      idx[a] = i;
      const double d = p[a] - (origin_[a] + i * spacing_);
      gap2 += d * d;
    }
    const double v = values_[(static_cast<std::size_t>(idx[2]) * dims_[1] + idx[1]) * dims_[0] + idx[0]];
    return v - std::sqrt(gap2) - slack_;
  }

  double spacing() const { return spacing_; }
  double cap() const { return cap_; }
  std::size_t vertex_count() const { return values_.size(); }

  static constexpr double kFar = 1e300;

 private:
  std::vector<float> values_;  // rounded down from the exact doubles
  Vec3 origin_ = Vec3::Zero();
  double spacing_ = 0.0, inv_spacing_ = 0.0, cap_ = 0.0, slack_ = 0.0;
  int dims_[3] = {0, 0, 0};
  bool empty_world_ = false;
};

/// Euclidean distance from `p` to the triangle (a, b, c) (closed, any shape,
/// degenerate ones included).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace nncd
