#pragma once
// An exact NN backend on CGAL 5.5's spatial searching, the CGAL peer of
// kd_tree: CGAL::Kd_tree (sliding-midpoint splits), CGAL::Orthogonal_k_
// neighbor_search for nearest and k-NN, Kd_tree::search with a fuzzy query
// for R-NN; on every BoxBoundedSpace (R^d L2/L1, SO(2), SO(3), products,
// powers), epsilon 0.
//
//  * Points are the space's canonical coordinates (SO(3) with qw >= 0, SO(2)
//    wrapped) as points of R^d that carry their Id. Queries are canonicalized
//    too: that changes no distance to a valid state, only CGAL's choice of
//    which child to visit first.
//  * CGAL's "transformed distance" is the nncd distance itself (no squares),
//    and every rectangle bound comes from space.box_lower_bound, so pruning is
//    exact on non-Euclidean spaces. Orthogonal_k_neighbor_search updates its
//    bound incrementally, assuming a Minkowski metric; here new_distance
//    instead tracks the node's box and recomputes box_lower_bound (see
//    cgal_kd_detail::CutRegion for why that is valid).
//  * R-NN: CGAL's Fuzzy_sphere decides containment with Euclidean geometry,
//    so a fuzzy query of our own tests rectangles with box_lower_bound <= r
//    and points with distance <= r, and collects (id, distance) as it goes.
//  * Ties: CGAL keeps an arbitrary k among states tied at the k-th distance
//    d_k. Every state CGAL evaluates is recorded; one at d_k that CGAL did
//    not evaluate lies in a subtree pruned at a bound of exactly d_k. If no
//    bound returned was d_k, the answer is the first k by closer() of the
//    recorded states at distance <= d_k; otherwise it is taken from
//    within(q, d_k), a second search (rare: bounds give a little away to
//    rounding, so they seldom equal a distance).
//  * insert(): CGAL's Kd_tree is static. An insert appends the point and drops
//    the tree; the next query (or remove) rebuilds it whole, O(n log n).
//    Inserts in a row cost O(1) each, but a planner that alternates insert
//    and query (RRT*) pays a full rebuild per query. That is CGAL's design,
//    and what this backend measures; build() builds at once.
//  * remove(): Kd_tree::remove unlinks the point from its leaf; boxes stay as
//    they were (still valid, looser). Removing with inserts pending rebuilds.
//  * Memory: coordinates are held twice (by id, and in CGAL's leaf order).
//  * More than bucket_size copies of one state are split off one per level
//    (sliding midpoint cannot separate equal points): depth grows linearly
//    with the number of exact duplicates of a state.
//
// CGAL's traits, the distance and the fuzzy query over the space's metric,
// and the box tracking of the k-NN bound are in nn/cgal_kd_detail.hpp.

#include <CGAL/Kd_tree.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Splitters.h>
#include <CGAL/iterator.h>

#include <algorithm>
#include <string>
#include <vector>

#include "nncd/nn/cgal_kd_detail.hpp"
#include "nncd/nn/id_set.hpp"
#include "nncd/nn/index.hpp"
#include "nncd/nn/neighbor_sort.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

struct CgalKdOptions {
  int bucket_size = 10;  // most points in a leaf (CGAL's default); >= 1
};

template <BoxBoundedSpace S>
class CgalKdTree final : public NearestNeighbors {
  using Point = cgal_kd_detail::Point;
  using Traits = cgal_kd_detail::Traits;
  using Splitter = CGAL::Sliding_midpoint<Traits>;
  using Tree = CGAL::Kd_tree<Traits, Splitter, CGAL::Tag_true, CGAL::Tag_false>;
  using Distance = cgal_kd_detail::Distance<S>;
  using KSearch = CGAL::Orthogonal_k_neighbor_search<Traits, Distance, Splitter, Tree>;

 public:
  CgalKdTree(S space, const StateStore& store, CgalKdOptions options = {})
      : NearestNeighbors(store),
        space_(std::move(space)),
        atoms_(space_.atoms()),
        dim_(space_.state_size()),
        tree_(Splitter(static_cast<unsigned>(std::max(options.bucket_size, 1))), Traits{dim_}) {
    if (options.bucket_size < 1) throw std::invalid_argument("CgalKdTree: bucket_size must be >= 1");
    if (store.state_size() != dim_) throw std::invalid_argument("CgalKdTree: store and space disagree on state size");
  }

  std::string name() const override { return "cgal_kd"; }

  void build(std::span<const Id> ids) override {
    for (Id id : ids) check_in_store(id);  // before clear(): a bad id leaves the index as it was
    clear();
    std::vector<Point> points;
    points.reserve(ids.size());
    for (Id id : ids)
      if (mark_present(id)) points.push_back({id, nullptr});
    tree_.insert(points.begin(), points.end());
    ensure_built();
  }

  void insert(Id id) override {
    if (mark_present(id)) tree_.insert(Point{id, nullptr});
  }

  bool remove(Id id) override {
    if (!ids_.contains(id)) return false;
    ensure_built();  // CGAL would build on its own, before our coordinates are in place
    const Point p{id, staging_.data() + static_cast<std::size_t>(id) * dim_};
    tree_.remove(p, [id](const Point& other) { return other.id == id; });
    ids_.erase(id);
    return true;
  }

  void clear() override {
    tree_.clear();
    ids_.clear();
    staging_.clear();
    layout_.clear();
  }

  std::size_t size() const override { return ids_.size(); }
  void list(std::vector<Id>& out) const override { ids_.list(out); }

  void nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const override {
    out.clear();
    if (k == 0 || ids_.size() == 0) return;
    ensure_built();
    const Point query = canonical_query(q);
    evaluated_.clear();
    {
      Distance distance(space_, atoms_, region_, evaluated_, stats_);
      KSearch search(tree_, query, static_cast<unsigned>(std::min(k, ids_.size())), 0.0, true, distance, false);
      stats_.nodes_visited += search.internals_visited() + search.leafs_visited();
      for (const auto& [point, d] : search) out.push_back({point.id, d});
    }
    sort_closest_first(out);
    if (!out.empty() && out.size() < ids_.size()) {
      // CGAL's set holds every state nearer than d_k, but maybe not all of
      // those at d_k (see the header comment).
      const double d_k = out.back().distance;
      if (region_.returned(d_k)) {
        search_within(query, d_k, out);
      } else {
        out.clear();
        for (const Neighbor& e : evaluated_)
          if (e.distance <= d_k) out.push_back(e);
        sort_closest_first(out);
      }
      out.resize(std::min(k, out.size()));
    }
    stats_.reported += out.size();
  }

  void within(const double* q, double r, std::vector<Neighbor>& out) const override {
    out.clear();
    if (ids_.size() == 0) return;
    ensure_built();
    search_within(canonical_query(q), r, out);
    stats_.reported += out.size();
  }

  const S& space() const { return space_; }

 private:
  void check_in_store(Id id) const {
    if (id >= store().size()) throw std::out_of_range("CgalKdTree: id " + std::to_string(id) + " is not in the store");
  }

  bool mark_present(Id id) {
    if (!ids_.add(id, store().size(), "CgalKdTree")) return false;
    // Canonical coordinates by id: what the points point at until a build.
    const std::size_t at = static_cast<std::size_t>(id) * dim_;
    if (staging_.size() < at + dim_)
      staging_.resize(std::max(at + dim_, std::min(2 * staging_.size(), store().size() * dim_)));
    std::copy_n(store()[id], dim_, staging_.begin() + at);
    space_.canonicalize(staging_.data() + at);
    return true;
  }

  // Builds the tree if inserts dropped it. Points are repointed at
  // staging_ (which may have moved since they were inserted), CGAL builds and
  // reorders them by leaf, then their coordinates are copied in that order.
  void ensure_built() const {
    if (ids_.size() == 0 || tree_.is_built()) return;
    for (const Point& p : tree_) p.x = staging_.data() + static_cast<std::size_t>(p.id) * dim_;
    tree_.build();
    layout_.resize(tree_.size() * dim_);
    double* at = layout_.data();
    for (const Point& p : tree_) {
      std::copy_n(p.x, dim_, at);
      p.x = at;
      at += dim_;
    }
  }

  Point canonical_query(const double* q) const {
    query_.assign(q, q + dim_);
    space_.canonicalize(query_.data());
    return {0, query_.data()};
  }

  // R-NN into `out`, sorted; the tree must be built and non-empty.
  void search_within(const Point& query, double r, std::vector<Neighbor>& out) const {
    out.clear();
    tree_.search(CGAL::Emptyset_iterator(), cgal_kd_detail::Ball<S>(space_, query.x, r, out, stats_));
    sort_closest_first(out);
  }

  S space_;
  std::vector<Atom> atoms_;
  int dim_;
  mutable Tree tree_;                   // rebuilt lazily by queries after inserts
  IdSet ids_;                           // CGAL's size() still counts removed points
  std::vector<double> staging_;         // canonical coordinates by id
  mutable std::vector<double> layout_;  // canonical coordinates in CGAL's point order
  mutable std::vector<double> query_;
  mutable cgal_kd_detail::CutRegion region_;
  mutable std::vector<Neighbor> evaluated_;  // by the last k-NN search
};

}  // namespace nncd
