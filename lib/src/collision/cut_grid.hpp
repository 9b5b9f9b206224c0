#pragma once
// Private to nncd_collision: where a traversal of a robot against the world
// may start below the world's root (docs/DESIGN.md, "The FCL checker").
//
// FCL's traversal of robot a against world b splits the world's node until
// it is smaller than the robot's root (its rule splits the larger box):
// every query first walks the world's hierarchy down to the robot's
// neighbourhood with the robot's whole box, a box test per node on the way.
// On a large world that walk is a large share of a query (measured on the
// RRT* states of the mesh problems: 15-45% of box tests). The nodes where
// the walk stops, the topmost nodes of the world smaller than the robot's
// root, form a cut of the world's tree (the start cut); this grid lists, per
// cell, the start-cut nodes whose box a robot root sphere centred in that
// cell may reach (a wall's large flat leaf is listed in a slab of cells,
// not a ball). A query whose root centre lies in a cell starts from the
// pairs (robot root, listed node) instead of walking down; one whose cell
// lists nothing, or that lies outside the grid, is free at once.
//
// Answers are unchanged. A contact is a robot triangle touching a world
// triangle; the robot's triangle lies in its root box, so in its root
// sphere, and the world's in the box of its start-cut ancestor, so the root
// sphere reaches that box and the node is listed in the query's cell. From
// the pair (robot root, node) the traversal descends as FCL's would below
// it (the walk splits the world's node exactly while it is not smaller
// than the robot's root), so it reaches the touching pair. A query that
// starts from the list also tests some pairs FCL would have set apart
// higher up, which costs a test and changes nothing.
//
// Memory: 4 bytes a cell and 4 a listed node, within a budget of 64 listed
// nodes a world triangle (at least 64K, at most 2M: 16 MB); robots whose
// roots agree share one grid.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "obb_hierarchy.hpp"

namespace nncd::detail {

class CutGrid {
 public:
  /// The grid for robot `a` against world `b`, or none when the walk it
  /// saves is short (a start cut of fewer than 64 nodes) or no cell size
  /// up to 1.5^8 times the first keeps it within budget. `slack` is the
  /// sphere test's absolute tolerance.
  static std::optional<CutGrid> build(const ObbHierarchy& a, const ObbHierarchy& b, double slack);

  /// The cell of `p` (a point in the world's frame), or -1 outside the
  /// grid. A front recorded from a cell's list (obb_collider.hpp) is a cut
  /// of the pairs below that list only, so it is kept with its cell.
  std::int64_t cell(const Vec3& p) const {
    const Vec3 q = (p - origin_) * inverse_cell_;
    // Negated so that a NaN coordinate is outside too.
    if (!(q.x() >= 0.0 && q.y() >= 0.0 && q.z() >= 0.0)) return -1;
    if (!(q.x() < dims_[0] && q.y() < dims_[1] && q.z() < dims_[2])) return -1;
    const auto x = static_cast<std::int64_t>(q.x()), y = static_cast<std::int64_t>(q.y()),
               z = static_cast<std::int64_t>(q.z());
    return (z * dims_[1] + y) * dims_[0] + x;
  }

  /// The start-cut nodes a robot root sphere centred in `cell` may reach,
  /// closest first for their size to a robot centred in the cell (as the
  /// collider orders two children: a query in contact meets a touching pair
  /// soon); none outside the grid (the robot is then apart from every
  /// triangle of the world).
  std::span<const int> nodes(std::int64_t cell) const {
    if (cell < 0) return {};
    return {nodes_.data() + offsets_[cell], nodes_.data() + offsets_[cell + 1]};
  }

  std::size_t cut_size() const { return cut_size_; }
  std::size_t longest() const { return longest_; }  // nodes of the longest cell
  /// Bytes held: 4 a cell and 4 a listed node.
  std::size_t bytes() const { return 4 * (offsets_.size() + nodes_.size()); }

 private:
  Vec3 origin_ = Vec3::Zero();
  double inverse_cell_ = 1.0;  // cells per unit length
  std::int64_t dims_[3] = {0, 0, 0};
  std::vector<std::uint32_t> offsets_;  // per cell, into nodes_ (one more than cells)
  std::vector<int> nodes_;              // start-cut nodes, cell by cell
  std::size_t cut_size_ = 0;
  std::size_t longest_ = 0;
};

}  // namespace nncd::detail
