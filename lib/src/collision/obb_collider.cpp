#include "obb_collider.hpp"

#include <algorithm>
#include <span>

#include <fcl/fcl.h>

// The traversal's steps, inlined into collide(): called per node pair, they
// are a few multiplications each, and a call per step costs as much again.
#define NNCD_HOT_INLINE [[gnu::always_inline]] inline

namespace nncd::detail {

namespace {

// Whether two oriented boxes are apart: the 15 separating axes of
// Gottschalk et al. (OBBTree, 1996), with FCL's tolerance (each |B_ij|
// grown by 1e-6, so that nearly parallel edges never separate falsely).
// FCL's obbDisjoint() computes the whole relative rotation and translation
// first; most pairs a traversal rejects fall on one of a's face axes, so
// this computes a row of the rotation only when its axis is tested. The
// axes tested are FCL's, and an axis separates here exactly when it does
// there (up to the rounding of a 3-term dot product, which FCL's tolerance
// dwarfs): the same pairs are rejected.
inline bool boxes_disjoint(const Eigen::Matrix3d& ax, const Vec3& a, const Eigen::Matrix3d& bx, const Vec3& b,
                           const Vec3& gap) {
  constexpr double reps = 1e-6;
  double B[3][3], Bf[3][3], T[3];
  for (int i = 0; i < 3; ++i) {
    const Vec3 axis = ax.col(i);
    T[i] = axis.dot(gap);
    double reach = a[i];
    for (int j = 0; j < 3; ++j) {
      B[i][j] = axis.dot(bx.col(j));
      Bf[i][j] = std::abs(B[i][j]) + reps;
      reach += Bf[i][j] * b[j];
    }
    if (std::abs(T[i]) > reach) return true;
  }
  for (int j = 0; j < 3; ++j) {
    const double s = B[0][j] * T[0] + B[1][j] * T[1] + B[2][j] * T[2];
    if (std::abs(s) > b[j] + Bf[0][j] * a[0] + Bf[1][j] * a[1] + Bf[2][j] * a[2]) return true;
  }
  // Edge pairs A_i x B_j: with (i1, i2) the other two axes of a and (j1, j2)
  // those of b, |T_i2 B_i1j - T_i1 B_i2j| > a_i1 Bf_i2j + a_i2 Bf_i1j +
  // b_j1 Bf_ij2 + b_j2 Bf_ij1.
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double s = T[i2] * B[i1][j] - T[i1] * B[i2][j];
      if (std::abs(s) > a[i1] * Bf[i2][j] + a[i2] * Bf[i1][j] + b[j1] * Bf[i][j2] + b[j2] * Bf[i][j1]) return true;
    }
  }
  return false;
}

// x with m x = v, by Cramer's rule on m's columns: for the near-rotations
// it is given, as exact as a factorisation and a few times cheaper.
inline Vec3 solve(const Eigen::Matrix3d& m, const Vec3& v) {
  const Vec3 c0 = m.col(0), c1 = m.col(1), c2 = m.col(2);
  const Vec3 c12 = c1.cross(c2);
  const double inverse_det = 1.0 / c0.dot(c12);
  return inverse_det * Vec3(v.dot(c12), c0.dot(v.cross(c2)), c0.dot(c1.cross(v)));
}

}  // namespace

ObbCollider::ObbCollider(const ObbHierarchy& a, const ObbHierarchy& b, std::shared_ptr<const CutGrid> grid)
    : a_(&a),
      b_(&b),
      slack_(sphere_slack(a, b)),
      centres_(b.spheres.size(), MappedCentre{Vec3::Zero(), 0, false}),
      triangle_stamp_(b.triangles.size(), 0),
      axes_(new Eigen::Matrix3d[b.boxes.size()]),
      triangles_(new std::array<Vec3, 3>[b.triangles.size()]),
      grid_(std::move(grid)) {
  stack_.reserve(kMaxFront + 256 + (grid_ ? grid_->longest() : 0));
  front_.reserve(kMaxFront);
  next_front_.reserve(kMaxFront);
}

NNCD_HOT_INLINE const Vec3& ObbCollider::mapped_centre(int i) {
  MappedCentre& m = centres_[i];
  if (m.stamp != query_) {
    m.stamp = query_;
    // fcl::overlap(R0, T0, b1, b2) computes R0 * b2.To + T0 for every pair;
    // the same expression, once. The axes wait for a box test (the sphere
    // test needs the centre alone).
    m.centre = r_ * b_->spheres[i].centre + t_;
    m.axis_mapped = false;
  }
  return m.centre;
}

NNCD_HOT_INLINE const Eigen::Matrix3d& ObbCollider::mapped_axis(int i) {
  MappedCentre& m = centres_[i];
  if (!m.axis_mapped) {
    m.axis_mapped = true;
    axes_[i].noalias() = r_ * b_->boxes[i].axis;  // fcl::overlap's R0 * b2.axis
  }
  return axes_[i];
}

NNCD_HOT_INLINE const std::array<Vec3, 3>& ObbCollider::mapped_triangle(int t) {
  std::array<Vec3, 3>& m = triangles_[t];
  if (triangle_stamp_[t] != query_) {
    triangle_stamp_[t] = query_;
    // Intersect::intersect_Triangle(P, Q, R, T) maps Q by R * Q + T first.
    for (int k = 0; k < 3; ++k) m[k] = r_ * b_->triangles[t][k] + t_;
  }
  return m;
}

bool ObbCollider::triangles_touch(int node_a, int node_b, TraversalCounts& counts) {
  ++counts.triangle_tests;
  const auto& p = a_->triangles[a_->boxes[node_a].triangle()];
  const auto& q = mapped_triangle(b_->boxes[node_b].triangle());
  return fcl::detail::Intersect<double>::intersect_Triangle(p[0], p[1], p[2], q[0], q[1], q[2]);
}

NNCD_HOT_INLINE ObbCollider::SphereFit ObbCollider::sphere_fit(int ia, int ib) {
  const ObbHierarchy::Sphere& x = a_->spheres[ia];
  const ObbHierarchy::Sphere& y = b_->spheres[ib];
  const double reach = x.radius + y.radius + slack_;
  return {(mapped_centre(ib) - x.centre).squaredNorm(), reach * reach};
}

NNCD_HOT_INLINE void ObbCollider::push_children(std::pair<int, int> first, std::pair<int, int> second,
                                                TraversalCounts& counts) {
  // The pair whose spheres are closer for their size (centre distance over
  // reach, compared squared and without a division) is visited first, pushed
  // last: a query in contact then reaches a touching pair sooner. Closer in
  // absolute overlap would prefer the larger spheres, which hold more that
  // does not touch. A free query opens the same pairs in another order.
  // Pairs whose spheres are apart are settled here, as apart() would settle
  // them when popped; the others skip the sphere test when popped.
  SphereFit f1 = sphere_fit(first.first, first.second);
  SphereFit f2 = sphere_fit(second.first, second.second);
  if (f2.distance2 * f1.reach2 < f1.distance2 * f2.reach2) {
    std::swap(first, second);
    std::swap(f1, f2);
  }
  for (const auto& [pair, fit] : {std::pair{second, f2}, std::pair{first, f1}}) {
    if (fit.apart()) {
      ++counts.sphere_rejects;
      remember(pair.first, pair.second);
    } else {
      stack_.push_back({pair.first, pair.second, true});
    }
  }
}

NNCD_HOT_INLINE bool ObbCollider::apart(int ia, int ib, TraversalCounts& counts) {
  if (sphere_fit(ia, ib).apart()) {
    ++counts.sphere_rejects;
    return true;
  }
  return boxes_apart(ia, ib, counts);
}

NNCD_HOT_INLINE bool ObbCollider::boxes_apart(int ia, int ib, TraversalCounts& counts) {
  const ObbHierarchy::Box& x = a_->boxes[ia];
  const ObbHierarchy::Box& y = b_->boxes[ib];
  const Vec3 gap = mapped_centre(ib) - a_->spheres[ia].centre;
  // FCL's BVTesting: its box test in a's box frame.
  ++counts.box_tests;
  return boxes_disjoint(x.axis, x.extent, mapped_axis(ib), y.extent, gap);
}

NNCD_HOT_INLINE void ObbCollider::remember(int ia, int ib) {
  if (!recording_) return;
  if (next_front_.size() == next_front_.capacity()) {  // never allocate in a query
    recording_ = false;
    return;
  }
  next_front_.emplace_back(ia, ib);
}

bool ObbCollider::collide(const Eigen::Isometry3d& ta, const Eigen::Isometry3d& tb, TraversalCounts& counts) {
  // FCL's relativeTransform(tf1, tf2): b's frame into a's.
  r_.noalias() = ta.linear().transpose() * tb.linear();
  t_.noalias() = ta.linear().transpose() * (tb.translation() - ta.translation());
  if (++query_ == 0) {  // the stamps wrapped: forget every mapping
    for (MappedCentre& m : centres_) m.stamp = 0;
    std::fill(triangle_stamp_.begin(), triangle_stamp_.end(), 0);
    query_ = 1;
  }
  if (witness_.first >= 0 && triangles_touch(witness_.first, witness_.second, counts)) return true;

  // Where the traversal starts (see the header): the last query's front when
  // this query is close to it; else the world's start cut listed for the
  // robot's cell when there is a grid; else the root pair.
  stack_.clear();
  next_front_.clear();
  recording_ = true;
  // Close: how far any point of b (within its root sphere) moved in a's
  // frame, against a tenth of a's root radius. Far jumps (uniform samples)
  // leave the front deep for nothing.
  const ObbHierarchy::Sphere& rb = b_->spheres[0];
  const double moved = (t_ - last_t_).norm() + (r_ - last_r_).norm() * (rb.centre.norm() + rb.radius);
  last_r_ = r_;
  last_t_ = t_;
  bool from_front = !front_.empty() && moved < 0.1 * a_->spheres[0].radius;
  if (grid_) {
    // a's root centre in b's frame (x_a = r_ x_b + t_), by solving rather
    // than by r_'s transpose: a pose's quaternion need not be of unit norm
    // (FCL takes the matrix it gives as it is), and then r_ is not a
    // rotation. A front recorded from one cell's list covers the pairs
    // below that list only.
    const std::int64_t cell = grid_->cell(solve(r_, a_->spheres[0].centre - t_));
    from_front = from_front && cell == front_cell_;
    front_cell_ = cell;
    if (!from_front) {
      const std::span<const int> nodes = grid_->nodes(cell);
      if (nodes.empty()) {  // nothing of b within reach of a's root sphere
        front_.clear();
        return false;
      }
      for (auto it = nodes.rbegin(); it != nodes.rend(); ++it) stack_.push_back({0, *it, false});
    }
  } else if (from_front) {
    if (apart(0, 0, counts)) {  // the root pair alone now sets the models apart
      front_.assign(1, {0, 0});
      return false;
    }
  } else {
    stack_.push_back({0, 0, false});
  }
  if (from_front)
    for (auto it = front_.rbegin(); it != front_.rend(); ++it)  // popped in the order recorded
      stack_.push_back({it->first, it->second, false});
  while (!stack_.empty()) {
    const Pending p = stack_.back();
    const int ia = p.a, ib = p.b;
    stack_.pop_back();
    if (p.spheres_overlap ? boxes_apart(ia, ib, counts) : apart(ia, ib, counts)) {
      remember(ia, ib);
      continue;
    }
    const ObbHierarchy::Box& x = a_->boxes[ia];
    const ObbHierarchy::Box& y = b_->boxes[ib];
    if (x.leaf() && y.leaf()) {
      if (triangles_touch(ia, ib, counts)) {
        witness_ = {ia, ib};
        front_.clear();  // the traversal stopped early: its front is not a cut
        return true;
      }
      remember(ia, ib);
      continue;
    }
    // FCL's firstOverSecond: split a when b is a leaf, or a is the larger.
    if (y.leaf() || (!x.leaf() && x.size > y.size))
      push_children({x.first_child, ib}, {x.first_child + 1, ib}, counts);
    else
      push_children({ia, y.first_child}, {ia, y.first_child + 1}, counts);
  }
  // A front only deepens; once it is much larger than a traversal from the
  // root would leave, the next query starts from the root again.
  if (!recording_ || (from_front && next_front_.size() > 2 * root_front_size_ + 16)) {
    front_.clear();
  } else {
    if (!from_front) root_front_size_ = next_front_.size();
    front_.swap(next_front_);
  }
  return false;
}

}  // namespace nncd::detail
