#pragma once
// Private to nncd_collision: a static AABB tree over the world's parts, the
// broad phase of the box and libccd checkers.
//
// Built once by median splits on the longest axis of the centroids; nodes
// are stored depth first with an escape index (where to go when a node is
// missed or a leaf is done), so a query walks an array without a stack and
// allocates nothing. A query costs O(log m + k) for k overlapping parts,
// whatever the sizes of the parts (long walls and small boxes mix freely,
// which a uniform grid handles badly). Boxes are closed: touching boxes
// overlap, so touching solids reach the narrow phase.

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include <Eigen/Geometry>

namespace nncd::detail {

/// A closed axis-aligned box as plain arrays (what the inner loops read).
struct Aabb {
  double lo[3] = {0.0, 0.0, 0.0};
  double hi[3] = {0.0, 0.0, 0.0};

  static Aabb from(const Eigen::AlignedBox3d& box) {
    Aabb out;
    for (int i = 0; i < 3; ++i) out.lo[i] = box.min()[i], out.hi[i] = box.max()[i];
    return out;
  }
  bool overlaps(const Aabb& o) const {
    // Bitwise & keeps it branch-free; closed intervals.
    return (lo[0] <= o.hi[0]) & (o.lo[0] <= hi[0]) & (lo[1] <= o.hi[1]) & (o.lo[1] <= hi[1]) & (lo[2] <= o.hi[2]) &
           (o.lo[2] <= hi[2]);
  }
  void extend(const Aabb& o) {
    for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], o.lo[i]), hi[i] = std::max(hi[i], o.hi[i]);
  }
  void inflate(double r) {
    for (int i = 0; i < 3; ++i) lo[i] -= r, hi[i] += r;
  }
};

class AabbTree {
 public:
  /// Item i is boxes[i].
  void build(const std::vector<Aabb>& boxes) {
    nodes_.clear();
    items_.resize(boxes.size());
    std::iota(items_.begin(), items_.end(), 0u);
    if (!boxes.empty()) build_node(boxes, 0, static_cast<std::uint32_t>(boxes.size()));
    item_boxes_.clear();
    for (std::uint32_t i : items_) item_boxes_.push_back(boxes[i]);
  }

  std::size_t size() const { return items_.size(); }

  /// Calls visit(item) for every item whose box overlaps `query` until visit
  /// returns true; returns whether one did.
  template <class Visit>
  bool any_of_overlapping(const Aabb& query, Visit&& visit) const {
    const auto n = static_cast<std::uint32_t>(nodes_.size());
    std::uint32_t i = 0;
    while (i < n) {
      const Node& node = nodes_[i];
      if (!node.box.overlaps(query)) {
        i = node.escape;
        continue;
      }
      if (node.count == 0) {  // internal: descend into the left child, stored next
        ++i;
        continue;
      }
      for (std::uint32_t k = node.first, end = node.first + node.count; k < end; ++k)
        if (item_boxes_[k].overlaps(query) && visit(items_[k])) return true;
      i = node.escape;
    }
    return false;
  }

 private:
  static constexpr std::uint32_t kLeafSize = 4;

  struct Node {
    Aabb box;
    std::uint32_t escape = 0;  // next node once this subtree is done or missed
    std::uint32_t first = 0;   // leaf: items_[first, first + count)
    std::uint32_t count = 0;   // 0 for internal nodes
  };

  void build_node(const std::vector<Aabb>& boxes, std::uint32_t begin, std::uint32_t end) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    Aabb box = boxes[items_[begin]];
    Aabb centres;
    for (int a = 0; a < 3; ++a) centres.lo[a] = centres.hi[a] = centre(boxes[items_[begin]], a);
    for (std::uint32_t k = begin; k < end; ++k) {
      const Aabb& b = boxes[items_[k]];
      box.extend(b);
      for (int a = 0; a < 3; ++a) {
        centres.lo[a] = std::min(centres.lo[a], centre(b, a));
        centres.hi[a] = std::max(centres.hi[a], centre(b, a));
      }
    }
    nodes_[index].box = box;
    if (end - begin <= kLeafSize) {
      nodes_[index].first = begin;
      nodes_[index].count = end - begin;
      nodes_[index].escape = index + 1;
      return;
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (centres.hi[a] - centres.lo[a] > centres.hi[axis] - centres.lo[axis]) axis = a;
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(items_.begin() + begin, items_.begin() + mid, items_.begin() + end,
                     [&](std::uint32_t x, std::uint32_t y) { return centre(boxes[x], axis) < centre(boxes[y], axis); });
    build_node(boxes, begin, mid);
    build_node(boxes, mid, end);
    nodes_[index].escape = static_cast<std::uint32_t>(nodes_.size());
  }

  static double centre(const Aabb& b, int axis) { return 0.5 * (b.lo[axis] + b.hi[axis]); }

  std::vector<Node> nodes_;
  std::vector<std::uint32_t> items_;  // item ids in leaf order
  std::vector<Aabb> item_boxes_;      // their boxes, same order (one cache line per test)
};

}  // namespace nncd::detail
