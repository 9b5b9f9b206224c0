#pragma once
// The CGAL side of CgalKdTree (nn/cgal_kd.hpp): the point type and the
// search traits, the distance (CGAL's OrthogonalDistance) and the fuzzy
// query (its FuzzyQueryItem) under the space's metric, box bounds from
// space.box_lower_bound, and CutRegion, the box tracking that makes the
// k-NN bound valid on non-Euclidean spaces.

#include <CGAL/Dimension.h>
#include <CGAL/Kd_tree_rectangle.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "nncd/nn/neighbor.hpp"
#include "nncd/space/atom.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

namespace cgal_kd_detail {

using Rectangle = CGAL::Kd_tree_rectangle<double, CGAL::Dynamic_dimension_tag>;

/// A point of the tree: its id and its coordinates, which live in the
/// index's arrays. `x` is mutable so that, after each build, the index can
/// repoint every point at a copy of the coordinates laid out in CGAL's leaf
/// order, so leaf scans stream through memory.
struct Point {
  Id id = 0;
  mutable const double* x = nullptr;
};

struct Coordinates {  // CGAL's Construct_cartesian_const_iterator_d
  using result_type = const double*;
  int dim = 0;
  const double* operator()(const Point& p) const { return p.x; }
  const double* operator()(const Point& p, int) const { return p.x + dim; }  // past the end
};

struct Traits {  // CGAL's SearchTraits
  using Dimension = CGAL::Dynamic_dimension_tag;
  using FT = double;
  using Point_d = Point;
  using Cartesian_const_iterator_d = const double*;
  using Construct_cartesian_const_iterator_d = Coordinates;
  int dim = 0;
  Coordinates construct_cartesian_const_iterator_d_object() const { return {dim}; }
};

/// An upper bound of the distance from q to any state in [lo, hi], atom by
/// atom (only CGAL's furthest-neighbour search uses it; nncd never does).
inline double box_upper_bound(const std::vector<Atom>& atoms, const double* q, const double* lo, const double* hi) {
  double sum = 0.0;
  for (const Atom& a : atoms) {
    double part = 0.0;
    switch (a.kind) {
      case AtomKind::kEuclideanL2:
      case AtomKind::kEuclideanL1:
        for (int i = a.offset; i < a.offset + a.state_size(); ++i) {
          const double far = std::max(std::abs(q[i] - lo[i]), std::abs(q[i] - hi[i]));
          part += a.kind == AtomKind::kEuclideanL2 ? far * far : far;
        }
        if (a.kind == AtomKind::kEuclideanL2) part = std::sqrt(part);
        break;
      case AtomKind::kSO2:
        part = std::numbers::pi;
        break;
      case AtomKind::kSO3:
        part = std::numbers::pi / 2.0;
        break;
    }
    sum += a.weight * part;
  }
  return sum * (1.0 + 1e-12) + 1e-300;  // rounding of the distance itself
}

/// The box of the node Orthogonal_k_neighbor_search is about to enter, which
/// its incremental new_distance(rd, old_off, new_off, cut) does not pass.
///
/// CGAL's search is a depth-first recursion visit(N, rd): at an internal node
/// it visits the nearer child with rd, then calls new_distance for the other
/// child, then visits it with the value returned, then restores its offset.
/// So rd is always a value this class returned (or the root's bound), that of
/// the nearest ancestor entered through an "other" edge. Each call pushes a
/// frame (the cut it applies and the bound it returned); at the next call,
/// frames above the one whose bound equals rd are finished and are popped,
/// restoring the box. This identifies the right frame because every bound
/// returned differs from the bounds of all frames live when it is pushed
/// (nudged down by an ulp if needed: a smaller lower bound stays valid), and
/// every frame pushed after a live frame F, while F is live, differs from F.
/// The box is then the tight root box cut by each live ancestor's face: a
/// superset of the node's points, so box_lower_bound of it is a valid bound.
/// Faces come back from new_off = q[cut] - face and are widened by the
/// rounding of that subtraction. Should rd ever match no frame (a traversal
/// other than this DFS), the box falls back to the root box, and the bound
/// to the larger of that box's and rd: still valid.
class CutRegion {
 public:
  void reset(const double* q, const Rectangle& root, int dim, double root_bound) {
    q_ = q;
    lo_.assign(root.lower(), root.lower() + dim);
    hi_.assign(root.upper(), root.upper() + dim);
    frames_.clear();
    frames_.push_back({root_bound, -1, 0.0, 0.0});
    returned_.clear();
  }

  /// Whether new_distance returned `bound` since the last reset.
  bool returned(double bound) const { return std::find(returned_.begin(), returned_.end(), bound) != returned_.end(); }

  template <class S>
  double enter(const S& space, double rd, double new_off, int cut) {
    while (frames_.size() > 1 && frames_.back().bound != rd) pop();
    frames_.push_back({0.0, cut, lo_[cut], hi_[cut]});
    // CGAL's new_off is q - upper child's low face (< 0) when the far child
    // is the upper one, else q - lower child's high face (>= 0).
    const double val = q_[cut];
    const double face = val - new_off;
    const double slack = 2.0 * std::numeric_limits<double>::epsilon() * (std::abs(val) + std::abs(face)) +
                         std::numeric_limits<double>::min();
    if (new_off < 0.0)
      lo_[cut] = std::max(lo_[cut], face - slack);
    else
      hi_[cut] = std::min(hi_[cut], face + slack);
    double bound = std::max(rd, space.box_lower_bound(q_, lo_.data(), hi_.data()));
    while (taken(bound)) bound = std::nextafter(bound, -std::numeric_limits<double>::infinity());
    frames_.back().bound = bound;
    returned_.push_back(bound);
    return bound;
  }

 private:
  struct Frame {
    double bound;
    int cut;        // -1 for the root
    double lo, hi;  // the box along `cut` before this frame
  };

  void pop() {
    const Frame& f = frames_.back();
    lo_[f.cut] = f.lo;
    hi_[f.cut] = f.hi;
    frames_.pop_back();
  }
  bool taken(double bound) const {
    for (std::size_t i = 0; i + 1 < frames_.size(); ++i)
      if (frames_[i].bound == bound) return true;
    return false;
  }

  const double* q_ = nullptr;
  std::vector<double> lo_, hi_;
  std::vector<Frame> frames_;
  std::vector<double> returned_;
};

/// CGAL's OrthogonalDistance for a space: the true distance, box bounds.
/// Every distance it evaluates is appended to `evaluated` (for ties).
template <BoxBoundedSpace S>
class Distance {
 public:
  using FT = double;
  using Point_d = Point;
  using Query_item = Point;
  using D = CGAL::Dynamic_dimension_tag;

  Distance(const S& space, const std::vector<Atom>& atoms, CutRegion& region, std::vector<Neighbor>& evaluated,
           NnStats& stats)
      : space_(&space), atoms_(&atoms), region_(&region), evaluated_(&evaluated), stats_(&stats) {}

  double transformed_distance(const Point& q, const Point& p) const {
    ++stats_->dist_evals;
    const double d = space_->distance(q.x, p.x);
    evaluated_->push_back({p.id, d});
    return d;
  }
  double transformed_distance(double d) const { return d; }
  double inverse_of_transformed_distance(double d) const { return d; }

  double min_distance_to_rectangle(const Point& q, const Rectangle& r) const {
    return space_->box_lower_bound(q.x, r.lower(), r.upper());
  }
  /// The root of a k-NN search: starts tracking boxes. `dists` is CGAL's own
  /// offset vector, which new_distance does not use.
  double min_distance_to_rectangle(const Point& q, const Rectangle& r, std::vector<double>&) const {
    const double bound = min_distance_to_rectangle(q, r);
    region_->reset(q.x, r, r.dimension(), bound);
    return bound;
  }
  double max_distance_to_rectangle(const Point& q, const Rectangle& r) const {
    return box_upper_bound(*atoms_, q.x, r.lower(), r.upper());
  }
  double max_distance_to_rectangle(const Point& q, const Rectangle& r, std::vector<double>&) const {
    return max_distance_to_rectangle(q, r);
  }

  /// Not the Minkowski update: the bound of the tracked box (CutRegion).
  double new_distance(double rd, double /*old_off*/, double new_off, int cut) const {
    return region_->enter(*space_, rd, new_off, cut);
  }

 private:
  const S* space_;
  const std::vector<Atom>* atoms_;
  CutRegion* region_;
  std::vector<Neighbor>* evaluated_;
  NnStats* stats_;
};

/// CGAL's FuzzyQueryItem for R-NN under the space's metric: it records every
/// point it contains, with its distance, as Kd_tree::search tests it.
template <BoxBoundedSpace S>
class Ball {
 public:
  using Point_d = Point;
  using FT = double;
  using Dimension = CGAL::Dynamic_dimension_tag;

  Ball(const S& space, const double* q, double r, std::vector<Neighbor>& out, NnStats& stats)
      : space_(&space), q_(q), r_(r), out_(&out), stats_(&stats) {}

  bool contains(const Point& p) const {
    ++stats_->dist_evals;
    const double d = space_->distance(q_, p.x);
    if (!(d <= r_)) return false;
    out_->push_back({p.id, d});
    return true;
  }
  bool inner_range_intersects(const Rectangle& box) const {
    ++stats_->nodes_visited;
    return space_->box_lower_bound(q_, box.lower(), box.upper()) <= r_;
  }
  /// Never: CGAL would then report a whole subtree without calling
  /// contains(), and every reported point needs its distance anyway.
  bool outer_range_contains(const Rectangle&) const { return false; }

 private:
  const S* space_;
  const double* q_;
  double r_;
  std::vector<Neighbor>* out_;
  NnStats* stats_;
};

}  // namespace cgal_kd_detail

}  // namespace nncd
