#include "nncd/collision/sphere_tree.hpp"

#include <algorithm>
#include <array>
#include <limits>

#include "nncd/collision/clearance_field.hpp"

namespace nncd {

namespace {

struct Builder {
  const TriangleMesh& body;
  std::vector<Eigen::AlignedBox3d> boxes;  // one per triangle
  std::vector<SphereNode>& nodes;
  int depth;

  // Fills nodes[slot] for the part of the surface inside `cell` (closed),
  // held by `tris`, and builds its children.
  void build(std::uint32_t slot, const Eigen::AlignedBox3d& cell, const std::vector<std::uint32_t>& tris, int level) {
    Eigen::AlignedBox3d tight;
    for (std::uint32_t t : tris) tight.extend(boxes[t].intersection(cell));
    nodes[slot].centre = tight.center();
    nodes[slot].radius = 0.5 * tight.diagonal().norm() * (1.0 + 1e-12);
    double nearest = std::numeric_limits<double>::infinity();
    for (std::uint32_t t : tris) {
      const auto& v = body.triangles[t];
      nearest = std::min(nearest, point_triangle_distance(nodes[slot].centre, body.vertices[v[0]], body.vertices[v[1]],
                                                          body.vertices[v[2]]));
    }
    nodes[slot].touches_surface = nearest < nodes[slot].radius * (1.0 - 1e-9);
    if (level >= depth) return;

    // Split in half along every axis that has a length (flat bodies do not
    // split across their thickness).
    const Vec3 mid = tight.center();
    const double scale = tight.diagonal().norm();
    std::array<bool, 3> split{};
    for (int a = 0; a < 3; ++a) split[a] = tight.sizes()[a] > 1e-9 * scale;
    std::vector<Eigen::AlignedBox3d> octants;
    for (int o = 0; o < 8; ++o) {
      bool duplicate = false;
      Vec3 lo = tight.min(), hi = tight.max();
      for (int a = 0; a < 3; ++a) {
        const bool upper = (o >> a) & 1;
        if (!split[a]) {
          duplicate = duplicate || upper;
          continue;
        }
        (upper ? lo : hi)[a] = mid[a];
      }
      if (!duplicate) octants.emplace_back(lo, hi);
    }
    std::vector<std::vector<std::uint32_t>> parts;
    std::vector<Eigen::AlignedBox3d> cells;
    for (const auto& octant : octants) {
      std::vector<std::uint32_t> inside;
      for (std::uint32_t t : tris)
        if (boxes[t].intersects(octant)) inside.push_back(t);
      if (inside.empty()) continue;
      parts.push_back(std::move(inside));
      cells.push_back(octant);
    }
    const auto first = static_cast<std::uint32_t>(nodes.size());
    nodes[slot].first_child = first;
    nodes[slot].child_count = static_cast<std::uint32_t>(parts.size());
    nodes.resize(nodes.size() + parts.size());
    for (std::size_t i = 0; i < parts.size(); ++i)
      build(first + static_cast<std::uint32_t>(i), cells[i], parts[i], level + 1);
  }
};

}  // namespace

SphereTree::SphereTree(const TriangleMesh& body, int depth) : depth_(depth) {
  if (body.empty()) return;
  Builder b{body, {}, nodes_, depth};
  std::vector<std::uint32_t> all(body.triangles.size());
  b.boxes.reserve(all.size());
  for (std::uint32_t i = 0; i < all.size(); ++i) {
    const auto& t = body.triangles[i];
    Eigen::AlignedBox3d box(body.vertices[t[0]]);
    box.extend(body.vertices[t[1]]).extend(body.vertices[t[2]]);
    b.boxes.push_back(box);
    all[i] = i;
  }
  nodes_.resize(1);
  b.build(0, body.bounding_box(), all, 0);
}

}  // namespace nncd
