#pragma once
// GNAT, the Geometric Near-neighbor Access Tree (Brin, VLDB 1995), built as
// OMPL builds it (NearestNeighborsGNATNoThreadSafety). It needs nothing of
// the space but its distance, so it serves every nncd::Space.
//
//  * A node holds a pivot state. A leaf also holds a bucket of states; an
//    inner node has children whose pivots a greedy k-centers pass chose from
//    the bucket it held before it split (the first center drawn from a Rng
//    seeded by GnatOptions::seed: the same seed and the same calls give the
//    same tree).
//  * Each node knows the range of distances from its pivot to the states
//    below it (its radius); each inner node knows, for every pair of children
//    (i, j), the range of distances from pivot i to the states of child j,
//    pivot j included. By the triangle inequality these bound the distance
//    from a query to a whole subtree from below.
//  * Queries go best-first (OMPL's order: smallest d(q, pivot) - radius
//    first). A subtree is pruned only when it lies strictly beyond the
//    current bound (KBest's, at least the k-th distance; or r) by a margin that covers rounding in the
//    computed metric (SO(3)'s acos loses up to ~5e-8 near 0), so results,
//    ties by id included, equal the linear oracle's exactly.
//  * insert() descends to the nearest pivot at each level, widening ranges
//    on the way, and splits a leaf that holds more than max_num_pts_per_leaf
//    states (and more than its degree). With rebalancing the whole tree is
//    rebuilt each time the size doubles, from degree * max_num_pts_per_leaf.
//  * remove() takes a bucket state out at once. A removed pivot stays as a
//    ghost (it still routes and prunes, it is never reported) until
//    removed_cache_size ghosts have piled up; then the tree is rebuilt.
//    insert() of a ghost revives it in place.
//  * stats().dist_evals counts every distance call, building included: reset
//    the stats after building to count query work alone.
//
// The node layout, the metric's rounding allowances, the within() collector
// and the greedy k-centers are in nn/gnat_detail.hpp.

#include <algorithm>
#include <cstdint>
#include <limits>

#include "nncd/nn/bucket.hpp"
#include "nncd/nn/gnat_detail.hpp"
#include "nncd/nn/id_set.hpp"
#include "nncd/nn/index.hpp"
#include "nncd/nn/k_best.hpp"
#include "nncd/nn/neighbor_sort.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

/// OMPL's GNAT parameters and defaults (OMPL's constructor has rebalancing
/// off; nncd turns it on).
struct GnatOptions {
  int degree = 8;                 // children of the root when it splits; >= 2
  int min_degree = 4;             // a child's degree is the parent's times its
  int max_degree = 12;            //   share of the states, clamped to these
  int max_num_pts_per_leaf = 50;  // a leaf splits above this many states; >= 1
  int removed_cache_size = 500;   // removed pivots kept as ghosts before a rebuild
  bool rebalancing = true;        // rebuild whenever the size doubles
  std::uint64_t seed = 1;         // first center of every k-centers split
};

template <Space S>
class Gnat final : public NearestNeighbors {
 public:
  Gnat(S space, const StateStore& store, GnatOptions options = {})
      : NearestNeighbors(store), space_(std::move(space)), options_(options), dim_(space_.state_size()) {
    if (options_.degree < 2) throw std::invalid_argument("Gnat: degree must be >= 2");
    if (options_.min_degree < 2) throw std::invalid_argument("Gnat: min_degree must be >= 2");
    if (options_.max_num_pts_per_leaf < 1) throw std::invalid_argument("Gnat: max_num_pts_per_leaf must be >= 1");
    if (options_.removed_cache_size < 0) throw std::invalid_argument("Gnat: removed_cache_size must be >= 0");
    if (store.state_size() != dim_) throw std::invalid_argument("Gnat: store and space disagree on state size");
    // OMPL's normalisation: min_degree <= degree <= max_degree.
    options_.min_degree = std::min(options_.min_degree, options_.degree);
    options_.max_degree = std::max(options_.max_degree, options_.degree);
    slack_ = gnat_detail::metric_slack(space_.atoms());
    child_dist_.resize(options_.max_degree);
    alive_.resize(options_.max_degree);
    clear();
  }

  std::string name() const override { return "gnat"; }

  void build(std::span<const Id> ids) override {
    clear();
    std::vector<Id> unique = ids_.add_all(ids, store().size(), "Gnat");
    location_.resize(store().size());
    build_tree(unique);
  }

  void insert(Id id) override {
    if (!mark_present(id)) return;
    if (location_[id].node != kNone) {  // a ghost pivot: still where it was
      nodes_[location_[id].node].pivot_live = true;
      --ghosts_;
      return;
    }
    if (root_ == kNone) {
      root_ = new_node(id, options_.degree);
      return;
    }
    const double* x = store()[id];
    int v = root_;
    while (nodes_[v].child_count > 0) {
      Node& n = nodes_[v];
      const int c = n.child_count;
      int nearest = 0;
      for (int i = 0; i < c; ++i) {
        child_dist_[i] = space_.distance(x, pivot_coords(n.first_child + i));
        if (child_dist_[i] < child_dist_[nearest]) nearest = i;
      }
      stats_.dist_evals += c;
      for (int i = 0; i < c; ++i) n.ranges[i * c + nearest].widen(child_dist_[i]);
      v = n.first_child + nearest;
      nodes_[v].radius.widen(child_dist_[nearest]);
    }
    append_to_bucket(v, id);
    if (!needs_split(nodes_[v])) return;
    if (ids_.size() >= rebuild_size_)
      rebuild();
    else
      split_from(v);
  }

  bool remove(Id id) override {
    if (!ids_.erase(id)) return false;
    const Location at = location_[id];
    if (ids_.size() == 0) {
      reset_tree();
    } else if (at.slot == kPivot) {
      nodes_[at.node].pivot_live = false;
      if (++ghosts_ >= static_cast<std::size_t>(options_.removed_cache_size)) rebuild();
    } else {
      Node& n = nodes_[at.node];
      if (const auto moved = bucket_swap_remove(n.ids, n.coords, at.slot, dim_)) location_[*moved].slot = at.slot;
      location_[id] = Location{};
    }
    return true;
  }

  void clear() override {
    reset_tree();
    ids_.clear();
    location_.clear();
    rng_.reseed(options_.seed);
    rebuild_size_ = options_.rebalancing ? static_cast<std::size_t>(options_.max_num_pts_per_leaf) * options_.degree
                                         : std::numeric_limits<std::size_t>::max();
  }

  std::size_t size() const override { return ids_.size(); }
  void list(std::vector<Id>& out) const override { ids_.list(out); }

  void nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const override {
    KBest best(k, out);
    if (k > 0) search(q, best);
    best.finish();
    stats_.reported += out.size();
  }

  void within(const double* q, double r, std::vector<Neighbor>& out) const override {
    out.clear();
    Within found{out, r};
    search(q, found);
    sort_closest_first(out);
    stats_.reported += out.size();
  }

  const S& space() const { return space_; }
  const GnatOptions& options() const { return options_; }
  /// Removed pivots still in the tree (tests of the lazy removal).
  std::size_t ghosts() const { return ghosts_; }

 private:
  using Range = gnat_detail::Range;
  using Node = gnat_detail::Node;
  using Location = gnat_detail::Location;
  using Pending = gnat_detail::Pending;
  using Within = gnat_detail::Within;
  static constexpr int kNone = gnat_detail::kNone;
  static constexpr int kPivot = gnat_detail::kPivot;
  static constexpr double kInf = gnat_detail::kInf;

  // gnat_detail::excluded() with this space's rounding allowance.
  bool excluded(double d, const Range& range, double bound) const {
    return gnat_detail::excluded(d, range, bound, slack_);
  }

  // --- storage -------------------------------------------------------------

  bool mark_present(Id id) {
    if (!ids_.add(id, store().size(), "Gnat")) return false;
    if (id >= location_.size()) location_.resize(id + 1);
    return true;
  }

  void reset_tree() {
    nodes_.clear();
    pivot_coords_.clear();
    std::fill(location_.begin(), location_.end(), Location{});
    root_ = kNone;
    ghosts_ = 0;
  }

  const double* pivot_coords(int node) const { return pivot_coords_.data() + static_cast<std::size_t>(node) * dim_; }

  int new_node(Id pivot, int degree) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    nodes_.back().pivot = pivot;
    nodes_.back().degree = degree;
    pivot_coords_.insert(pivot_coords_.end(), store()[pivot], store()[pivot] + dim_);
    location_[pivot] = {index, kPivot};
    return index;
  }

  void append_to_bucket(int node, Id id, const double* x) {
    Node& n = nodes_[node];
    location_[id] = {node, static_cast<int>(n.ids.size())};
    n.ids.push_back(id);
    n.coords.insert(n.coords.end(), x, x + dim_);
  }
  void append_to_bucket(int node, Id id) { append_to_bucket(node, id, store()[id]); }

  // --- building ------------------------------------------------------------

  // OMPL's bulk build: the first state is the root's pivot, the rest its
  // bucket, split recursively. `ids` are present and unique.
  void build_tree(const std::vector<Id>& ids) {
    if (ids.empty()) return;
    root_ = new_node(ids.front(), options_.degree);
    nodes_[root_].ids.reserve(ids.size() - 1);
    nodes_[root_].coords.reserve((ids.size() - 1) * dim_);
    for (std::size_t i = 1; i < ids.size(); ++i) append_to_bucket(root_, ids[i]);
    split_from(root_);
    while (rebuild_size_ <= ids_.size() && rebuild_size_ < std::numeric_limits<std::size_t>::max() / 2)
      rebuild_size_ *= 2;
  }

  // Rebuilds from the live states: drops the ghosts and rebalances.
  void rebuild() {
    std::vector<Id> ids;
    list(ids);
    reset_tree();
    build_tree(ids);
  }

  bool needs_split(const Node& n) const {
    const std::size_t s = n.ids.size();
    return n.child_count == 0 && s > static_cast<std::size_t>(options_.max_num_pts_per_leaf) &&
           s > static_cast<std::size_t>(n.degree) && s >= n.split_at;
  }

  // Splits `node` and then every new child that needs it (a work list, so
  // no recursion however deep the tree).
  void split_from(int node) {
    std::vector<int> work{node};
    while (!work.empty()) {
      const int v = work.back();
      work.pop_back();
      if (needs_split(nodes_[v])) split(v, work);
    }
  }

  void split(int v, std::vector<int>& work) {
    std::vector<Id> ids;
    std::vector<double> coords;
    ids.swap(nodes_[v].ids);
    coords.swap(nodes_[v].coords);
    const int s = static_cast<int>(ids.size());
    const int k = std::min(nodes_[v].degree, s);
    k_centers_.choose(space_, coords, s, k, slack_, rng_, stats_);
    const std::vector<int>& centers = k_centers_.centers();
    const int c = static_cast<int>(centers.size());
    if (c < 2) {  // all duplicates (up to rounding): stay a leaf until it doubles
      ids.swap(nodes_[v].ids);
      coords.swap(nodes_[v].coords);
      nodes_[v].split_at = 2 * static_cast<std::size_t>(s);
      return;
    }
    const int first = static_cast<int>(nodes_.size());
    center_of_.assign(s, kNone);
    for (int m = 0; m < c; ++m) {
      center_of_[centers[m]] = m;
      new_node(ids[centers[m]], 0);
    }
    std::vector<Range> ranges(static_cast<std::size_t>(c) * c);
    for (int j = 0; j < s; ++j) {
      const double* row = k_centers_.distances(j);
      int m = center_of_[j];
      if (m == kNone) {
        m = 0;
        for (int i = 1; i < c; ++i)
          if (row[i] < row[m]) m = i;
      }
      for (int i = 0; i < c; ++i) ranges[i * c + m].widen(row[i]);
      if (center_of_[j] != kNone) continue;
      nodes_[first + m].radius.widen(row[m]);
      append_to_bucket(first + m, ids[j], coords.data() + static_cast<std::size_t>(j) * dim_);
    }
    for (int m = 0; m < c; ++m) {
      Node& child = nodes_[first + m];
      const int share = static_cast<int>(static_cast<std::size_t>(c) * child.ids.size() / s);
      child.degree = std::clamp(share, options_.min_degree, options_.max_degree);
      if (needs_split(child)) work.push_back(first + m);
    }
    Node& n = nodes_[v];
    n.first_child = first;
    n.child_count = c;
    n.ranges = std::move(ranges);
  }

  // --- queries -------------------------------------------------------------

  // Best-first search; `found` is a KBest or a Within.
  template <class Found>
  void search(const double* q, Found& found) const {
    if (root_ == kNone) return;
    queue_.clear();
    const double d = space_.distance(q, pivot_coords(root_));
    ++stats_.dist_evals;
    if (nodes_[root_].pivot_live) found.offer(nodes_[root_].pivot, d);
    visit(root_, q, found);
    while (!queue_.empty()) {
      std::pop_heap(queue_.begin(), queue_.end(), gnat_detail::later);
      const Pending next = queue_.back();
      queue_.pop_back();
      if (!excluded(next.distance, nodes_[next.node].radius, found.bound())) visit(next.node, q, found);
    }
  }

  // Scans the bucket, measures the children's pivots (in order, each one
  // possibly ruling siblings out through the ranges), and queues the
  // children whose radius the query's ball may reach.
  template <class Found>
  void visit(int v, const double* q, Found& found) const {
    ++stats_.nodes_visited;
    const Node& n = nodes_[v];
    const double* x = n.coords.data();
    for (std::size_t i = 0; i < n.ids.size(); ++i, x += dim_) found.offer(n.ids[i], space_.distance(q, x));
    stats_.dist_evals += n.ids.size();
    const int c = n.child_count;
    if (c == 0) return;
    double* dist = child_dist_.data();
    char* alive = alive_.data();
    std::fill_n(alive, c, 1);
    for (int i = 0; i < c; ++i) {
      if (!alive[i]) continue;
      const int child = n.first_child + i;
      dist[i] = space_.distance(q, pivot_coords(child));
      ++stats_.dist_evals;
      if (nodes_[child].pivot_live) found.offer(nodes_[child].pivot, dist[i]);
      const double bound = found.bound();
      if (bound == kInf) continue;
      const Range* row = n.ranges.data() + static_cast<std::size_t>(i) * c;
      for (int j = 0; j < c; ++j)
        if (alive[j] && j != i && excluded(dist[i], row[j], bound)) alive[j] = 0;
    }
    const double bound = found.bound();
    for (int i = 0; i < c; ++i) {
      const Node& child = nodes_[n.first_child + i];
      if (!alive[i] || excluded(dist[i], child.radius, bound)) continue;
      queue_.push_back({dist[i] - child.radius.hi, dist[i], n.first_child + i});
      std::push_heap(queue_.begin(), queue_.end(), gnat_detail::later);
    }
  }

  S space_;
  GnatOptions options_;
  int dim_;
  double slack_ = 0.0;  // absolute rounding allowance of the metric
  std::vector<Node> nodes_;
  std::vector<double> pivot_coords_;  // per node, dim_ doubles
  IdSet ids_;                         // live in the index
  std::vector<Location> location_;    // by id: where it sits (ghosts included)
  int root_ = kNone;
  std::size_t ghosts_ = 0;
  std::size_t rebuild_size_ = 0;
  Rng rng_;
  // Scratch of splits (k-centers) and of queries (single-threaded by contract).
  gnat_detail::GreedyKCenters k_centers_;
  std::vector<int> center_of_;
  mutable std::vector<double> child_dist_;
  mutable std::vector<char> alive_;
  mutable std::vector<Pending> queue_;
};

}  // namespace nncd
