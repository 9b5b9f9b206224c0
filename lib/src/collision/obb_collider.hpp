#pragma once
// Private to nncd_collision: FCL's mesh-against-mesh collision traversal for
// oriented boxes (the OBB half of OBBRSS, what OMPL.app builds), run over a
// flat copy of FCL's own bounding-volume hierarchies, with FCL's own box test
// (fcl::obbDisjoint) and triangle test (Intersect::intersect_Triangle).
//
// Every test's floating-point inputs are those of fcl::collide(), and every
// pair FCL would open is opened unless a touching triangle pair was found
// first, so the answer is FCL's bit for bit; what differs is the cost of
// getting there (docs/DESIGN.md, "Collision"):
//  - no virtual call per node pair and no recursion (an explicit stack);
//  - each node and triangle of the second model is mapped into the first
//    model's frame once per query, not once per pair it meets (FCL maps it
//    again for every pair: 36 multiplications per box test, 27 per triangle);
//  - a bounding-sphere test before the box test: spheres apart by a margin
//    mean boxes apart, and FCL's box test on such a pair (it is conservative)
//    could at most lead to triangle tests that all fail;
//  - the triangle pair that touched last is tried first (consecutive checks
//    of a planner are close: a contact usually persists);
//  - of the two child pairs of an opened pair, the one whose bounding
//    spheres are closer for their size (centre distance over radius sum) is
//    visited first (FCL: always the left), so a query in contact reaches a
//    touching pair sooner; a free query opens the same pairs in another
//    order;
//  - a query against a large world starts below the world's root: the
//    topmost world nodes smaller than the robot's root (where FCL's rule
//    starts splitting the robot) are listed per cell of a grid, and a query
//    starts from the pairs (robot root, node) of its cell's list
//    (cut_grid.hpp), skipping the walk down the world with the robot's
//    whole box that FCL makes on every query;
//  - a free query starts where the last one stopped: the pairs it found
//    apart or tested as leaves (its front, a cut of the tree of pairs, so
//    every triangle pair lies below exactly one of them) are tested first,
//    and only those that now overlap are opened, when the pose moved by
//    less than a tenth of the first model's size since the last query.
//    Close consecutive poses (a motion's states) skip the pairs above the
//    front. It is Ehmann and
//    Lin's front tracking, which FCL has (BVHFrontList) but OMPL.app does
//    not use. The answer is unchanged: a touching triangle pair has
//    overlapping boxes all the way up, so both ways reach it.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "cut_grid.hpp"
#include "obb_hierarchy.hpp"

namespace nncd::detail {

/// Counts of one traversal, added to by collide().
struct TraversalCounts {
  std::uint64_t box_tests = 0;       // FCL box tests run
  std::uint64_t sphere_rejects = 0;  // pairs set apart by their spheres alone
  std::uint64_t triangle_tests = 0;  // FCL triangle tests run
};

/// Queries of model a against model b; holds the per-query caches of b.
class ObbCollider {
 public:
  /// `grid` (may be null: every query starts at the root pair) is b's start
  /// cut for a's root (CutGrid::build(a, b, sphere_slack(a, b))); robots of
  /// one root radius and size share it.
  ObbCollider(const ObbHierarchy& a, const ObbHierarchy& b, std::shared_ptr<const CutGrid> grid = nullptr);

  /// The sphere test's absolute tolerance for a against b.
  static double sphere_slack(const ObbHierarchy& a, const ObbHierarchy& b) {
    // Rounding in the sphere test is relative to the coordinates involved;
    // the test only rejects pairs apart by more than this.
    return 1e-9 * (1.0 + a.scale + b.scale);
  }

  /// Whether a at pose ta and b at pose tb touch, by FCL's rules.
  bool collide(const Eigen::Isometry3d& ta, const Eigen::Isometry3d& tb, TraversalCounts& counts);

 private:
  struct MappedCentre {  // a node of b's centre in a's frame, and when it was mapped
    Vec3 centre;
    std::uint32_t stamp;  // the query that mapped the centre (0: none)
    bool axis_mapped;     // axes_[i] is this query's too
  };
  static constexpr std::size_t kMaxFront = 4096;  // pairs kept; a larger front is dropped

  const Vec3& mapped_centre(int i);           // the node's centre in a's frame, mapped once per query
  const Eigen::Matrix3d& mapped_axis(int i);  // ... and its axes (after mapped_centre(i) this query)
  struct Pending {                            // a node pair on the stack
    int a, b;
    bool spheres_overlap;  // its sphere test passed when it was pushed
  };

  // A node pair's bounding spheres.
  struct SphereFit {
    double distance2;  // centre distance^2
    double reach2;     // (radius sum + tolerance)^2
    bool apart() const { return distance2 > reach2; }
  };

  bool apart(int ia, int ib, TraversalCounts& counts);        // sphere, then FCL's box test
  bool boxes_apart(int ia, int ib, TraversalCounts& counts);  // FCL's box test alone
  SphereFit sphere_fit(int ia, int ib);
  void push_children(std::pair<int, int> first, std::pair<int, int> second, TraversalCounts& counts);
  void remember(int ia, int ib);  // onto the next front
  const std::array<Vec3, 3>& mapped_triangle(int t);
  bool triangles_touch(int node_a, int node_b, TraversalCounts& counts);

  const ObbHierarchy* a_;
  const ObbHierarchy* b_;
  Eigen::Matrix3d r_;  // b's frame to a's: FCL's relativeTransform
  Vec3 t_;
  Eigen::Matrix3d last_r_ = Eigen::Matrix3d::Zero();  // the last query's
  Vec3 last_t_ = Vec3::Zero();
  double slack_ = 0.0;  // absolute tolerance of the sphere test
  std::uint32_t query_ = 0;
  std::vector<MappedCentre> centres_;          // by node of b
  std::vector<std::uint32_t> triangle_stamp_;  // query that mapped it
  // Written before read (the stamps say when): left uninitialised, so that
  // building a collider on a large world touches no memory it will not use.
  std::unique_ptr<Eigen::Matrix3d[]> axes_;
  std::unique_ptr<std::array<Vec3, 3>[]> triangles_;
  std::vector<Pending> stack_;
  std::vector<std::pair<int, int>> front_, next_front_;
  std::size_t root_front_size_ = 0;      // the front a traversal from the root left
  bool recording_ = true;                // false once the next front overflowed
  std::pair<int, int> witness_{-1, -1};  // leaf pair of the last contact
  std::shared_ptr<const CutGrid> grid_;  // where a query starts, when the world is large
  std::int64_t front_cell_ = -1;         // the grid cell front_ was recorded from
};

}  // namespace nncd::detail
