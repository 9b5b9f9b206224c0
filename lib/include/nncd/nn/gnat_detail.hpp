#pragma once
// The parts of Gnat (nn/gnat.hpp) apart from the tree and its queries: the
// node layout, the rounding allowances of the metric that keep pruning
// exact, the within() collector and the greedy k-centers that pick a
// split's pivots.

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

#include "nncd/core/rng.hpp"
#include "nncd/nn/neighbor.hpp"
#include "nncd/space/atom.hpp"

namespace nncd::gnat_detail {

inline constexpr int kNone = -1;
inline constexpr int kPivot = -1;  // Location::slot of a pivot
inline constexpr double kInf = std::numeric_limits<double>::infinity();
// Rounding allowances of the computed metric (see metric_slack).
inline constexpr double kRelativeSlack = 1e-12;
inline constexpr double kSo2Slack = 1e-13;
inline constexpr double kSo3Slack = 4e-7;

/// A range of distances; empty (lo > hi) until widened.
struct Range {
  double lo = kInf, hi = -kInf;
  void widen(double d) {
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
};
struct Node {
  Id pivot = 0;
  bool pivot_live = true;
  int degree = 0;           // children to make when it splits
  int first_child = kNone;  // children are contiguous in nodes_
  int child_count = 0;
  std::size_t split_at = 0;    // after a split that found < 2 centers, retry at this size
  Range radius;                // distances from the pivot to the states below
  std::vector<Id> ids;         // a leaf's bucket, pivot excluded
  std::vector<double> coords;  // copies of the bucket's states, contiguous
  std::vector<Range> ranges;   // inner: [i * child_count + j], pivot i to child j
};
/// Where a state sits: its node, and its slot in the bucket or kPivot.
struct Location {
  int node = kNone;
  int slot = kPivot;  // index in the node's bucket, or kPivot
};
/// A node in the best-first queue.
struct Pending {
  double key;       // OMPL's queue order: d - radius.hi, smallest first
  double distance;  // from the query to the node's pivot
  int node;
};
/// The heap order of the queue: smallest key first.
inline bool later(const Pending& a, const Pending& b) { return a.key > b.key; }

/// The within() collector: the interface of KBest that the search uses.
struct Within {
  std::vector<Neighbor>& out;
  double r;
  void offer(Id id, double d) {
    if (d <= r) out.push_back({id, d});
  }
  double bound() const { return r; }
};

/// The computed metric obeys the triangle inequality only up to rounding:
/// relative for sums and square roots, absolute for angles (SO(2) wraps at
/// 2 pi; SO(3)'s acos near 1 turns a 1e-16 dot product error into ~5e-8).
/// A bound takes three distances, so the allowance covers three errors.
/// Returns the absolute part for a space of these atoms.
inline double metric_slack(const std::vector<Atom>& atoms) {
  double slack = 0.0;
  for (const Atom& a : atoms) {
    if (a.kind == AtomKind::kSO3) slack += kSo3Slack * a.weight;
    if (a.kind == AtomKind::kSO2) slack += kSo2Slack * a.weight;
  }
  return slack;
}

/// True when every state whose distance from a pivot lies in `range` is
/// surely farther than `bound` from a query at distance d from that pivot;
/// slack: metric_slack() of the space.
inline bool excluded(double d, const Range& range, double bound, double slack) {
  if (range.lo > range.hi) return true;  // nothing there
  const double tolerance = slack + kRelativeSlack * (d + bound + range.hi);
  return d - bound > range.hi + tolerance || d + bound < range.lo - tolerance;
}

/// Greedy k-centers (OMPL's GreedyKCenters): a random first center, then
/// each next one the state farthest from the centers so far. A state within
/// the metric's rounding of every center is a duplicate, never a new
/// center. Its arrays are kept between splits.
class GreedyKCenters {
 public:
  /// Up to k centers among the s states of `coords` (state_size() doubles
  /// each), drawn with `rng`; counts the distances in stats.
  template <class S>
  void choose(const S& space, const std::vector<double>& coords, int s, int k, double slack, Rng& rng, NnStats& stats) {
    const int dim = space.state_size();
    k_ = k;
    centers_.clear();
    dists_.resize(static_cast<std::size_t>(s) * k);
    min_dist_.assign(s, kInf);
    centers_.push_back(static_cast<int>(rng.below(s)));
    min_dist_[centers_.back()] = -kInf;
    for (;;) {
      const int i = static_cast<int>(centers_.size()) - 1;
      const double* center = coords.data() + static_cast<std::size_t>(centers_[i]) * dim;
      int farthest = kNone;
      double far = slack;
      for (int j = 0; j < s; ++j) {
        const double d = space.distance(coords.data() + static_cast<std::size_t>(j) * dim, center);
        dists_[static_cast<std::size_t>(j) * k + i] = d;
        min_dist_[j] = std::min(min_dist_[j], d);
        if (min_dist_[j] > far) far = min_dist_[j], farthest = j;
      }
      stats.dist_evals += s;
      if (i + 1 == k || farthest == kNone) return;
      centers_.push_back(farthest);
      min_dist_[farthest] = -kInf;
    }
  }

  /// The centers chosen, as indices into the states.
  const std::vector<int>& centers() const { return centers_; }
  /// Row j: the distances from state j to each center, in center order.
  const double* distances(int j) const { return dists_.data() + static_cast<std::size_t>(j) * k_; }

 private:
  int k_ = 0;
  std::vector<int> centers_;
  std::vector<double> dists_, min_dist_;  // dists_: s x k
};

}  // namespace nncd::gnat_detail
