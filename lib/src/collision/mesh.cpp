#include "nncd/collision/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nncd {

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Isometry3d& pose) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.reserve(vertices.size() + other.vertices.size());
  for (const Vec3& v : other.vertices) vertices.push_back(pose * v);
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

void TriangleMesh::append_box(const Vec3& lower, const Vec3& upper) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  // Corner i has x from bit 0, y from bit 1, z from bit 2.
  for (int i = 0; i < 8; ++i)
    vertices.emplace_back(i & 1 ? upper.x() : lower.x(), i & 2 ? upper.y() : lower.y(), i & 4 ? upper.z() : lower.z());
  static constexpr std::uint32_t kFaces[12][3] = {
      {0, 2, 1}, {1, 2, 3},  // z = lower
      {4, 5, 6}, {5, 7, 6},  // z = upper
      {0, 1, 4}, {1, 5, 4},  // y = lower
      {2, 6, 3}, {3, 6, 7},  // y = upper
      {0, 4, 2}, {2, 4, 6},  // x = lower
      {1, 3, 5}, {3, 7, 5},  // x = upper
  };
  for (const auto& f : kFaces) triangles.push_back({base + f[0], base + f[1], base + f[2]});
}

Vec3 TriangleMesh::vertex_average() const {
  Vec3 sum = Vec3::Zero();
  if (vertices.empty()) return sum;
  for (const Vec3& v : vertices) sum += v;
  return sum / static_cast<double>(vertices.size());
}

Eigen::AlignedBox3d TriangleMesh::bounding_box() const {
  Eigen::AlignedBox3d box;  // empty
  for (const auto& t : triangles)
    for (std::uint32_t i : t) box.extend(vertices[i]);
  return box;
}

double TriangleMesh::radius_about(const Vec3& centre) const {
  double r2 = 0.0;
  for (const auto& t : triangles)
    for (std::uint32_t i : t) r2 = std::max(r2, (vertices[i] - centre).squaredNorm());
  return std::sqrt(r2);
}

void TriangleMesh::translate(const Vec3& offset) {
  for (Vec3& v : vertices) v += offset;
}

TriangleMesh box_mesh(const Vec3& lower, const Vec3& upper) {
  TriangleMesh mesh;
  mesh.append_box(lower, upper);
  return mesh;
}

namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

bool inside_triangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     const Eigen::Vector2d& c) {
  return cross2(a, b, p) >= 0.0 && cross2(b, c, p) >= 0.0 && cross2(c, a, p) >= 0.0;
}

// Ear clipping of a simple polygon given counter-clockwise; O(n^3) at worst,
// which is nothing for the polygons scenes are made of.
std::vector<std::array<std::uint32_t, 3>> triangulate(const std::vector<Eigen::Vector2d>& poly) {
  std::vector<std::uint32_t> left(poly.size());
  for (std::uint32_t i = 0; i < left.size(); ++i) left[i] = i;
  std::vector<std::array<std::uint32_t, 3>> out;
  while (left.size() > 3) {
    bool clipped = false;
    for (std::size_t i = 0; i < left.size() && !clipped; ++i) {
      const std::uint32_t ia = left[(i + left.size() - 1) % left.size()], ib = left[i],
                          ic = left[(i + 1) % left.size()];
      const auto &a = poly[ia], &b = poly[ib], &c = poly[ic];
      if (cross2(a, b, c) <= 0.0) continue;  // reflex or degenerate corner
      bool empty = true;
      for (std::uint32_t j : left)
        if (j != ia && j != ib && j != ic && inside_triangle(poly[j], a, b, c)) empty = false;
      if (!empty) continue;
      out.push_back({ia, ib, ic});
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) throw std::invalid_argument("prism_mesh: polygon is not simple");
  }
  out.push_back({left[0], left[1], left[2]});
  return out;
}

}  // namespace

TriangleMesh prism_mesh(const std::vector<Eigen::Vector2d>& polygon, double z0, double z1) {
  if (polygon.size() < 3) throw std::invalid_argument("prism_mesh: need at least 3 vertices");
  double area2 = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const auto& p = polygon[i];
    const auto& q = polygon[(i + 1) % polygon.size()];
    area2 += p.x() * q.y() - q.x() * p.y();
  }
  if (area2 == 0.0 || !std::isfinite(area2)) throw std::invalid_argument("prism_mesh: polygon has no area");
  std::vector<Eigen::Vector2d> ccw = polygon;
  if (area2 < 0.0) std::reverse(ccw.begin(), ccw.end());
  const auto n = static_cast<std::uint32_t>(ccw.size());

  TriangleMesh mesh;
  for (const auto& p : ccw) mesh.vertices.emplace_back(p.x(), p.y(), z0);
  for (const auto& p : ccw) mesh.vertices.emplace_back(p.x(), p.y(), z1);
  for (const auto& t : triangulate(ccw)) {
    mesh.triangles.push_back({t[0], t[2], t[1]});              // bottom, facing -z
    mesh.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});  // top, facing +z
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    mesh.triangles.push_back({i, j, j + n});
    mesh.triangles.push_back({i, j + n, i + n});
  }
  return mesh;
}

}  // namespace nncd
