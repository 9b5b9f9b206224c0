#pragma once
// The one interface of every NN backend (linear, kd_tree, gnat, cgal_kd,
// random_grid). An index holds ids of states in a StateStore; queries take a
// state. One virtual call per query, never per distance: each backend is a
// template over the Space, so its distance loop inlines.
//
// Contract (checked against the linear oracle in tests/):
//  * build(ids) replaces the contents; insert(id) adds one id; remove(id)
//    takes one out (false if absent). The store must outlive the index and
//    states of indexed ids must not change.
//  * nearest(q): the nearest indexed state, or nothing when empty.
//  * nearest_k(q, k, out): the min(k, size()) nearest, sorted.
//  * within(q, r, out): every indexed state with distance <= r, sorted.
//  * all_pairs_within(r, out): every pair {i, j}, i < j, at distance <= r,
//    sorted by (i, j). The default loops over within().
//  * Results are true distances, ordered by closer() (ties by id).
//  * An approximate backend (random_grid) says so in exact(); it may miss
//    neighbours but never reports a false one.
//  * Queries are const but count work in stats(): do not query one index
//    from several threads at once.

#include <algorithm>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "nncd/nn/neighbor.hpp"
#include "nncd/nn/state_store.hpp"

namespace nncd {

enum class NnQuery { kNearest, kNearestK, kWithin, kAllPairs, kInsert, kRemove };
/// The NN-query capability word of `query` ("nearest", "knn", ...), as the
/// registry's entries list them (defined in factory.cpp).
std::string_view nn_query_capability(NnQuery query);

class NearestNeighbors {
 public:
  virtual ~NearestNeighbors() = default;

  virtual std::string name() const = 0;
  /// The structure answering now: name(), except for a backend that picks
  /// one (auto: "linear" or "kd_tree", each kind of query's where they
  /// differ), for the run record.
  virtual std::string structure() const { return name(); }
  virtual bool exact() const { return true; }
  virtual bool supports(NnQuery) const { return true; }

  /// The radius the next queries will ask (a batch planner says it before
  /// build()). A backend designed for one radius (random_grid) re-designs
  /// for it; the others ignore it.
  virtual void expect_radius(double) {}
  virtual void build(std::span<const Id> ids) = 0;
  virtual void insert(Id id) = 0;
  virtual bool remove(Id) { unsupported("remove"); }
  virtual void clear() = 0;
  virtual std::size_t size() const = 0;

  /// The default asks nearest_k for one; backends with a faster path override.
  virtual std::optional<Neighbor> nearest(const double* q) const {
    nearest_k(q, 1, nearest_scratch_);
    if (nearest_scratch_.empty()) return std::nullopt;
    return nearest_scratch_.front();
  }
  virtual void nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const = 0;
  virtual void within(const double* q, double r, std::vector<Neighbor>& out) const = 0;

  virtual void all_pairs_within(double r, std::vector<NeighborPair>& out) const {
    out.clear();
    std::vector<Id> ids;
    list(ids);
    std::vector<Neighbor> near;
    for (Id i : ids) {
      within(store()[i], r, near);
      for (const Neighbor& n : near)
        if (n.id > i) out.push_back({i, n.id, n.distance});
    }
    std::sort(out.begin(), out.end(), pair_before);
  }

  /// Every indexed id, in no particular order.
  virtual void list(std::vector<Id>& out) const = 0;

  const StateStore& store() const { return *store_; }
  const NnStats& stats() const { return stats_; }
  void reset_stats() { stats_ = {}; }

 protected:
  explicit NearestNeighbors(const StateStore& store) : store_(&store) {}

  [[noreturn]] void unsupported(const char* what) const {
    throw std::logic_error("NN backend " + name() + " does not support " + what);
  }

  const StateStore* store_;
  mutable NnStats stats_;

 private:
  mutable std::vector<Neighbor> nearest_scratch_;
};

}  // namespace nncd
