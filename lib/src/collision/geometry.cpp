#include "nncd/collision/geometry.hpp"

#include <algorithm>

namespace nncd {

void Geometry::add_mesh(const TriangleMesh& part, const Eigen::Isometry3d& pose) {
  mesh.append(part, pose);
  if (!part.empty()) boxes_exact = convex_exact = false;
}

void Geometry::add_box(const Vec3& lower, const Vec3& upper) {
  mesh.append_box(lower, upper);
  boxes.push_back({lower, upper});
  ConvexPart hull;
  for (int i = 0; i < 8; ++i)
    hull.points.emplace_back(i & 1 ? upper.x() : lower.x(), i & 2 ? upper.y() : lower.y(),
                             i & 4 ? upper.z() : lower.z());
  convex_parts.push_back(std::move(hull));
}

void Geometry::add_convex_prism(const std::vector<Eigen::Vector2d>& polygon, double z0, double z1) {
  mesh.append(prism_mesh(polygon, z0, z1));
  ConvexPart hull;
  for (const auto& p : polygon) {
    hull.points.emplace_back(p.x(), p.y(), z0);
    hull.points.emplace_back(p.x(), p.y(), z1);
  }
  convex_parts.push_back(std::move(hull));
  // An axis-aligned rectangle is a box too, so box-only checkers keep working
  // on scenes made of such prisms.
  bool is_box = false;
  if (polygon.size() == 4) {
    Eigen::AlignedBox2d rect;
    for (const auto& p : polygon) rect.extend(p);
    bool axis_aligned = true;
    for (const auto& p : polygon)
      axis_aligned = axis_aligned && (p.x() == rect.min().x() || p.x() == rect.max().x()) &&
                     (p.y() == rect.min().y() || p.y() == rect.max().y());
    if (axis_aligned) {
      boxes.push_back({Vec3(rect.min().x(), rect.min().y(), std::min(z0, z1)),
                       Vec3(rect.max().x(), rect.max().y(), std::max(z0, z1))});
      is_box = true;
    }
  }
  if (!is_box) boxes_exact = false;
}

void Geometry::translate(const Vec3& offset) {
  mesh.translate(offset);
  for (Box& b : boxes) {
    b.lower += offset;
    b.upper += offset;
  }
  for (ConvexPart& part : convex_parts)
    for (Vec3& p : part.points) p += offset;
}

}  // namespace nncd
