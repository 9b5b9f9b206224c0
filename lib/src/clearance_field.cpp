#include "nncd/collision/clearance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nncd {

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Closest point by Voronoi regions (Ericson, Real-Time Collision
  // Detection, 5.1.5); degenerate triangles fall into the edge cases.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double den = d1 - d3;
    const double v = den > 0.0 ? d1 / den : 0.0;
    return (p - (a + v * ab)).norm();
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double den = d2 - d6;
    const double w = den > 0.0 ? d2 / den : 0.0;
    return (p - (a + w * ac)).norm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double den = (d4 - d3) + (d5 - d6);
    const double w = den > 0.0 ? (d4 - d3) / den : 0.0;
    return (p - (b + w * (c - b))).norm();
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // A degenerate triangle whose regions above did not catch p: the
    // nearest of its three edges.
    auto segment = [&](const Vec3& s, const Vec3& e) {
      const Vec3 d = e - s;
      const double len2 = d.squaredNorm();
      const double t = len2 > 0.0 ? std::clamp((p - s).dot(d) / len2, 0.0, 1.0) : 0.0;
      return (p - (s + t * d)).norm();
    };
    return std::min({segment(a, b), segment(b, c), segment(c, a)});
  }
  const double v = vb / sum, w = vc / sum;
  return (p - (a + v * ab + w * ac)).norm();
}

ClearanceField::ClearanceField(const TriangleMesh& world, const Eigen::AlignedBox3d& region, int cells,
                               double cap) {
  if (world.empty()) {
    empty_world_ = true;
    return;
  }
  const Vec3 size = region.sizes();
  const double longest = size.maxCoeff();
  if (!(longest > 0.0) || cells < 1 || !(cap > 0.0)) return;  // degenerate: clears nothing
  spacing_ = longest / cells;
  inv_spacing_ = 1.0 / spacing_;
  cap_ = cap;
  origin_ = region.min();
  for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>(std::ceil(size[a] * inv_spacing_)) + 1;
  const std::size_t total = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  std::vector<double> exact(total, cap);

  // Each triangle updates the vertices within `cap` of its box: every
  // distance below cap is found, by the triangle that attains it.
  for (const auto& t : world.triangles) {
    const Vec3 &a = world.vertices[t[0]], &b = world.vertices[t[1]], &c = world.vertices[t[2]];
    const Vec3 lo = a.cwiseMin(b).cwiseMin(c).array() - cap;
    const Vec3 hi = a.cwiseMax(b).cwiseMax(c).array() + cap;
    int from[3], to[3];
    for (int k = 0; k < 3; ++k) {
      from[k] = std::max(0, static_cast<int>(std::floor((lo[k] - origin_[k]) * inv_spacing_)));
      to[k] = std::min(dims_[k] - 1, static_cast<int>(std::ceil((hi[k] - origin_[k]) * inv_spacing_)));
    }
    for (int z = from[2]; z <= to[2]; ++z)
      for (int y = from[1]; y <= to[1]; ++y)
        for (int x = from[0]; x <= to[0]; ++x) {
          const Vec3 g = origin_ + spacing_ * Vec3(x, y, z);
          double& slot = exact[(static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x];
          slot = std::min(slot, point_triangle_distance(g, a, b, c));
        }
  }
  values_.resize(total);
  for (std::size_t i = 0; i < total; ++i) {
    float f = static_cast<float>(exact[i]);
    if (static_cast<double>(f) > exact[i]) f = std::nextafter(f, 0.0f);
    values_[i] = f;
  }
  // Rounding in the distances, the vertex positions and the caller's
  // transforms is relative to the size of the scene; this absorbs it.
  slack_ = 1e-9 * (region.diagonal().norm() + region.min().norm() + region.max().norm());
}

}  // namespace nncd
