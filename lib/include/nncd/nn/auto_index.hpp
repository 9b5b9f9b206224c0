#pragma once
// The `auto` backend: the structure that answers fastest at the index's
// size, from a cost model of where a kd-tree starts to pay (docs/DESIGN.md,
// "Choosing the structure").
//
// A kd-tree prunes only once it has split on most coordinates: with n
// states and leaves of a dozen, it has log2(n / 12) levels, so in d
// dimensions a query visits about every leaf until n is far above 2^d, and
// then the tree's bookkeeping costs more than the distances it saves. The
// linear scan has no bookkeeping. So `auto` scans while the index holds
// fewer than
//
//   n*(d) = max(min_tree_size, crossover_scale * 2^(crossover_exponent d))
//
// states (d the space's dimension) and moves to a kd-tree, built once from
// every indexed state, when it grows past n*. It never moves back (a tree
// shrunk by removals is still a tree). The parameters are options of
// the registry entry; their defaults are fitted by
// tools/calibrate_auto.py from bench's NN_Grow family (the RRT* pattern:
// insert, nearest, R-NN, from an empty index) on the development machine,
// and the same tool fits them on any other.
//
// While it scans, a space with an SO(3) atom scans with bounded distances
// (distance_within against the best distance so far, for nearest and k-NN,
// or the radius): the chord of SO(3) then sets most states aside without
// their acos, which is most of such a distance's cost (space/so3.hpp). A
// product with an SO(3) atom (SE(3), robot powers of it) also bounds every
// state's distance first, a chunk of states at a time, in vector arithmetic
// (scan_bounds.hpp), and computes the bounded distance only for the states
// whose bound does not already put them past the bound: a square root, a
// division (the part's share of the bound) and a quaternion product saved
// for most states (NN_Grow: SE(3) 1.7x at n = 1000, SE(3)^6 2.8x). Other
// spaces scan with plain distances: there the distance is as cheap as its
// bound (SE(2)^8 within r_n at n = 10^4 went 0.8x with the bounds).
//
// Exact: each answer is the active structure's, which is the oracle's, or
// the oracle's by the same comparisons (a state is skipped only when it is
// surely beyond the bound, and a bounded distance is the distance whenever
// it can matter).

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "nncd/nn/index.hpp"
#include "nncd/nn/k_best.hpp"
#include "nncd/nn/kd_tree.hpp"
#include "nncd/nn/linear.hpp"
#include "nncd/nn/scan_bounds.hpp"

namespace nncd {

struct AutoOptions {
  // n* = max(min_tree_size, crossover_scale * 2^(crossover_exponent d)).
  double crossover_scale = 4.9;
  double crossover_exponent = 1.24;
  int min_tree_size = 150;
  KdTreeOptions tree;  // the kd-tree's own options, once it answers
};

/// n* of AutoOptions for a space of dimension d.
inline std::size_t auto_crossover(const AutoOptions& o, int dimension) {
  const double n = std::max(double(o.min_tree_size), o.crossover_scale * std::exp2(o.crossover_exponent * dimension));
  return n >= 1e15 ? std::size_t(1e15) : static_cast<std::size_t>(std::ceil(n));
}

template <BoxBoundedSpace S>
class AutoIndex final : public NearestNeighbors {
 public:
  AutoIndex(S space, const StateStore& store, AutoOptions options = {})
      : NearestNeighbors(store),
        space_(std::move(space)),
        options_(options),
        crossover_(auto_crossover(options, space_.dimension())),
        bounded_scan_(has_rotation3(space_)),
        prefilters_(bounded_scan_ && space_.atoms().size() >= 2),
        linear_(space_, store),
        bounds_(space_.atoms()) {}

  std::string name() const override { return "auto"; }
  std::string structure() const override { return tree_ ? tree_->name() : linear_.name(); }
  /// The size at which the kd-tree takes over.
  std::size_t crossover() const { return crossover_; }

  void build(std::span<const Id> ids) override {
    clear();
    if (ids.size() >= crossover_) return build_tree(ids);
    linear_.build(ids);
    if (prefilters_)
      for (Id id : linear_.ids()) bounds_.push_back(store()[id]);
  }
  void insert(Id id) override {
    if (tree_) return tree_->insert(id);
    const std::size_t before = linear_.size();
    linear_.insert(id);
    if (linear_.size() == before) return;  // already indexed
    if (prefilters_) bounds_.push_back(store()[id]);
    if (linear_.size() >= crossover_) grow_tree();
  }
  bool remove(Id id) override {
    if (tree_) return tree_->remove(id);
    const std::size_t slot = linear_.slot_of(id);
    if (!linear_.remove(id)) return false;
    if (prefilters_) bounds_.swap_remove(slot);  // the same move as the scan's
    return true;
  }
  void clear() override {
    tree_.reset();
    linear_.clear();
    bounds_.clear();
  }
  std::size_t size() const override { return active().size(); }
  void list(std::vector<Id>& out) const override { active().list(out); }

  /// Below this many states the scan goes without the lower bounds: their
  /// pass costs more than it saves (NN_Grow at n = 100).
  static constexpr std::size_t kPrefilterSize = 48;

  std::optional<Neighbor> nearest(const double* q) const override {
    if (scans_bounded()) return scan_nearest(q);
    return answer([&](const auto& index) { return index.nearest(q); });
  }
  void nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const override {
    if (scans_bounded()) return scan_nearest_k(q, k, out);
    answer([&](const auto& index) { index.nearest_k(q, k, out); });
  }
  void within(const double* q, double r, std::vector<Neighbor>& out) const override {
    if (scans_bounded()) return scan_within(q, r, out);
    answer([&](const auto& index) { index.within(q, r, out); });
  }
  void all_pairs_within(double r, std::vector<NeighborPair>& out) const override {
    if (prefilters_ && !tree_) return scan_all_pairs(r, out);
    answer([&](const auto& index) { index.all_pairs_within(r, out); });
  }

 private:
  NearestNeighbors& active() { return tree_ ? static_cast<NearestNeighbors&>(*tree_) : linear_; }
  const NearestNeighbors& active() const { return tree_ ? static_cast<const NearestNeighbors&>(*tree_) : linear_; }

  // `query` on the structure that answers, called through its final type (no
  // second virtual call), its work then counted as this index's. The inner
  // index is this object's own member, never a const object.
  template <class Query>
  decltype(auto) answer(Query&& query) const {
    if (tree_) return counted(*tree_, query);
    return counted(const_cast<LinearIndex<S>&>(linear_), query);
  }
  template <class Index, class Query>
  decltype(auto) counted(Index& index, Query& query) const {
    struct Absorb {
      NnStats& into;
      Index& from;
      ~Absorb() {
        into.dist_evals += from.stats().dist_evals;
        into.nodes_visited += from.stats().nodes_visited;
        into.reported += from.stats().reported;
        from.reset_stats();
      }
    } absorb{stats_, index};
    return query(std::as_const(index));
  }

  static bool has_rotation3(const S& space) {
    for (const Atom& atom : space.atoms())
      if (atom.kind == AtomKind::kSO3) return true;
    return false;
  }
  bool scans_bounded() const { return bounded_scan_ && !tree_; }  // prefilters_ implies bounded_scan_

  // The linear scan, skipping states surely beyond bound() (the header):
  // visit(id, d, b) for each state whose bounded distance d against the
  // bound b was computed. Returns how many were.
  // `first`: the scan starts at that slot (the self-join's later states).
  template <class Bound, class Visit>
  std::size_t scan(const double* q, Bound&& bound, Visit&& visit, std::size_t first = 0) const {
    const std::span<const Id> ids = linear_.ids();
    const bool prefilter = prefilters_ && ids.size() >= kPrefilterSize;
    double lower[ScanBounds::kChunk];
    std::size_t evaluated = 0;
    for (std::size_t start = first; start < ids.size(); start += ScanBounds::kChunk) {
      const std::size_t n = std::min(ScanBounds::kChunk, ids.size() - start);
      if (prefilter) bounds_.chunk_bounds(q, start, n, lower);
      for (std::size_t j = 0; j < n; ++j) {
        const double b = bound();
        if (prefilter && bounds_.skips(lower[j], b)) continue;
        ++evaluated;
        const Id id = ids[start + j];
        visit(id, space_.distance_within(q, store()[id], b), b);
      }
    }
    return evaluated;
  }

  std::optional<Neighbor> scan_nearest(const double* q) const {
    std::optional<Neighbor> best;
    double bound = std::numeric_limits<double>::infinity();
    stats_.dist_evals += scan(
        q, [&] { return bound; },
        [&](Id id, double d, double b) {
          if (d > b) return;
          const Neighbor n{id, d};
          if (!best || closer(n, *best)) {
            best = n;
            bound = d;
          }
        });
    stats_.reported += best.has_value();
    return best;
  }
  void scan_nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const {
    KBest best(k, out);
    if (k > 0)
      stats_.dist_evals += scan(
          q, [&] { return best.bound(); },
          [&](Id id, double d, double b) {
            if (d <= b) best.offer(id, d);
          });
    best.finish();
    stats_.reported += out.size();
  }
  void scan_within(const double* q, double r, std::vector<Neighbor>& out) const {
    out.clear();
    stats_.dist_evals += scan(
        q, [&] { return r; },
        [&](Id id, double d, double) {
          if (d <= r) out.push_back({id, d});
        });
    std::sort(out.begin(), out.end(), closer);
    stats_.reported += out.size();
  }

  // LinearIndex's self-join through scan(): each state against every later
  // one, so only the pairs the bounds leave within r get their exact
  // distance. The same pairs, in the same order, as the plain self-join
  // (distance_within is the distance up to its bound). Only where the scans
  // prefilter: on Euclidean and SO(2) products the plain join is as fast
  // (R^9-R^32 0.96-1.16x) or faster (SE(2)^8 0.87x), since their bound is
  // the distance itself.
  void scan_all_pairs(double r, std::vector<NeighborPair>& out) const {
    out.clear();
    const std::span<const Id> ids = linear_.ids();
    for (std::size_t a = 0; a < ids.size(); ++a)
      stats_.dist_evals += scan(
          store()[ids[a]], [r] { return r; },
          [&](Id b, double d, double) {
            if (d <= r) out.push_back({std::min(ids[a], b), std::max(ids[a], b), d});
          },
          a + 1);
    std::sort(out.begin(), out.end(), pair_before);
    stats_.reported += out.size();
  }

  void build_tree(std::span<const Id> ids) {
    tree_ = std::make_unique<KdTree<S>>(space_, store(), options_.tree);
    tree_->build(ids);
  }
  void grow_tree() {
    std::vector<Id> ids;
    linear_.list(ids);
    build_tree(ids);
    linear_.clear();
    bounds_.clear();
  }

  S space_;
  AutoOptions options_;
  std::size_t crossover_;
  bool bounded_scan_;  // the space has an SO(3) atom
  bool prefilters_;    // ... and another atom
  LinearIndex<S> linear_;
  ScanBounds bounds_;  // the scanned states by coordinate, in linear_'s order
  std::unique_ptr<KdTree<S>> tree_;
};

}  // namespace nncd
