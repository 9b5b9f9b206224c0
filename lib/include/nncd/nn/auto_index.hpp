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
// While it scans, a space with an SO(3) atom scans with distance_within
// against the best distance so far (nearest, k-NN) or the radius: the
// chord of SO(3) then sets most states aside without their acos, which is
// most of such a distance's cost (space/so3.hpp). Other spaces scan with
// plain distances, which are as cheap as the bounded ones there.
//
// Exact: each answer is the active structure's, which is the oracle's, or
// the oracle's by the same comparisons (a bounded distance is the distance
// whenever it can matter).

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
        linear_(space_, store) {}

  std::string name() const override { return "auto"; }
  std::string structure() const override { return tree_ ? tree_->name() : linear_.name(); }
  /// The size at which the kd-tree takes over.
  std::size_t crossover() const { return crossover_; }

  void build(std::span<const Id> ids) override {
    clear();
    if (ids.size() >= crossover_)
      build_tree(ids);
    else
      linear_.build(ids);
  }
  void insert(Id id) override {
    if (tree_) return tree_->insert(id);
    linear_.insert(id);
    if (linear_.size() >= crossover_) grow_tree();
  }
  bool remove(Id id) override { return active().remove(id); }
  void clear() override {
    tree_.reset();
    linear_.clear();
  }
  std::size_t size() const override { return active().size(); }
  void list(std::vector<Id>& out) const override { active().list(out); }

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
  bool scans_bounded() const { return bounded_scan_ && !tree_; }

  // The linear scan's answers, by bounded distances (the header).
  std::optional<Neighbor> scan_nearest(const double* q) const {
    std::optional<Neighbor> best;
    double bound = std::numeric_limits<double>::infinity();
    const std::span<const Id> ids = linear_.ids();
    for (Id id : ids) {
      const double d = space_.distance_within(q, store()[id], bound);
      if (d > bound) continue;
      const Neighbor n{id, d};
      if (!best || closer(n, *best)) {
        best = n;
        bound = d;
      }
    }
    stats_.dist_evals += ids.size();
    stats_.reported += best.has_value();
    return best;
  }
  void scan_nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const {
    KBest best(k, out);
    const std::span<const Id> ids = linear_.ids();
    if (k > 0)
      for (Id id : ids) {
        const double bound = best.bound();
        const double d = space_.distance_within(q, store()[id], bound);
        if (d <= bound) best.offer(id, d);
      }
    best.finish();
    stats_.dist_evals += k > 0 ? ids.size() : 0;
    stats_.reported += out.size();
  }
  void scan_within(const double* q, double r, std::vector<Neighbor>& out) const {
    out.clear();
    const std::span<const Id> ids = linear_.ids();
    for (Id id : ids) {
      const double d = space_.distance_within(q, store()[id], r);
      if (d <= r) out.push_back({id, d});
    }
    std::sort(out.begin(), out.end(), closer);
    stats_.dist_evals += ids.size();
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
  }

  S space_;
  AutoOptions options_;
  std::size_t crossover_;
  bool bounded_scan_;  // the space has an SO(3) atom
  LinearIndex<S> linear_;
  std::unique_ptr<KdTree<S>> tree_;
};

}  // namespace nncd
