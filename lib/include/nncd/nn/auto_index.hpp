#pragma once
// The `auto` backend: the linear scan while a kd-tree would not pay, the
// kd-tree once it does, decided on the index's own states and queries
// (docs/DESIGN.md, "Choosing the structure").
//
// Whether a kd-tree beats a scan depends on the data, not on d alone: the
// tree prunes only once it has split on every coordinate the queries'
// distances depend on, and a planner's states fill far fewer dimensions
// than the space has (two rigid bodies on a floor tens of units wide are
// twelve-dimensional, but their rotations weigh little against their
// translations and the tree prunes as in six). So `auto` tries a tree:
//
//  * It decides per kind of query (nearest, k-NN, R-NN, the all-pairs
//    self-join). A kind scans until the index holds min_tree_size states.
//    Its next query then joins a trial: a kd-tree built from every state
//    (or the one another kind keeps) answers the next probe_queries queries
//    of the kinds on trial (its answers are exact, so they are auto's),
//    while inserts and removals reach every structure the index keeps.
//  * It prices each trial query twice, in distance evaluations, from work
//    that is counted, not timed (so the same run makes the same choice on
//    any machine and load): the tree's as it did it, dist_evals + node_cost
//    nodes_visited; the scan's as it would have done it, n states (bound_cost
//    n, or l2_bound_cost n in R^d, + the answers where the scan bounds
//    states first, see below).
//  * If the tree's total is lower, the kinds on trial stay on it, for good
//    (a tree shrunk by removals is still a tree). Otherwise they scan on and
//    are tried again at twice the size: the trial builds then cost O(log n)
//    per state. A tree priced at over twice the scan after 4 queries ends
//    the trial there, and the next is at four times the size: a losing
//    trial's queries and builds are what auto pays over the scan where the
//    scan wins (NN_Grow R9-R16 at n = 1000 lost 11-13% with full trials at
//    every doubling).
//  * Kinds asked together (RRT*'s nearest and R-NN) share one trial and are
//    decided together, on their summed prices: the tree's upkeep on inserts
//    is in node_cost, fitted on such mixes, so it is priced right only for
//    the mix (decided each on its own, RRT*'s nearest queries took the tree
//    in R^8 at 10^4 states: 0.84x for them, 0.90x for the run,
//    docs/PERFORMANCE.md). A kind joins a trial only at its start (before
//    kFewestProbes queries); one asked later scans until it has a trial of
//    its own, so one structure can win one kind and lose another on the
//    same states (R^12 at 10^5: nearest 62 us on the tree, R-NN at the
//    tree's radius 733 us on it, 150 us scanned). A self-join that finds a
//    trial past its start ends it first.
//  * The tree is kept while a kind is on it or on trial. The scan is
//    dropped when a won trial leaves every kind asked so far on the tree,
//    and rebuilt from the tree when a kind needs it again (one asked later,
//    or one whose trial lost): an index whose kinds differ keeps both, and
//    pays both upkeeps on an insert.
//
// node_cost and the bound costs are options of the registry entry; their
// defaults are fitted by tools/calibrate_auto.py from bench's NN_Grow
// family on the development machine, and the same tool fits them on any
// other. A node visit's cost (with the tree's upkeep on inserts, which the
// fit takes in) depends on how the tree bounds a cell, hence one node_cost
// per kind:
//  - from the split planes crossed (Euclidean and SO(2) spaces), a node
//    costs about as much as a distance whatever the state size (the fit
//    from R^3 to R^16 at n = 300-1000: 8.1-12.1 distances; its upkeep
//    widens boxes of the state's size), so plane_node_cost is in distance
//    evaluations;
//  - from each child's tight box (spaces with an SO(3) atom), a node is
//    priced at box_node_cost / (state size + 6) distance evaluations (a
//    distance costs about state size + 6 steps). Since box bounds lost
//    their branches the fit no longer gives one number of steps: SE(3)
//    fits 15-19, SE(3)^2 and SE(3)^4 0-6, where the tree loses on its
//    distances alone whatever the price. The default is the tool's median,
//    5.9; at SE(3)'s own 16 auto kept the scan on SE(3) to 3000 states,
//    1.2x slower than the tree there (docs/PERFORMANCE.md).
// Fitted on uniform growths at the sizes trials are made at, these prices
// pick the faster structure on RRT*'s own trees from R^3 to SE(3)^6, or one
// level with it (docs/PERFORMANCE.md).
//
// A self-join whose trial is due is decided before it starts: the trial
// tree answers the trial's remaining radius queries at indexed states spread
// over the index's order (discarded), priced as above, and the join then
// runs on the winner.
//
// While it scans, a space with an SO(3) atom scans with bounded distances
// (distance_within against the best distance so far for nearest, KBest's
// bound for k-NN, or the radius): the chord of SO(3) then sets most states aside without
// their acos, which is most of such a distance's cost (space/so3.hpp). A
// product with an SO(3) atom (SE(3), robot powers of it) also bounds every
// state's distance first, a chunk of states at a time, in vector arithmetic
// (scan_bounds.hpp), and computes the bounded distance only for the states
// whose bound does not already put them past the bound: a square root, a
// division (the part's share of the bound) and a quaternion product saved
// for most states (NN_Grow: SE(3) 1.7x at n = 1000, SE(3)^6 2.8x). R^d
// under L2 scans the same way, its pass giving squared distances: no square
// root, and four states a vector instruction, for every state the bound
// rules out. Other spaces scan with plain distances: there the distance is
// as cheap as its bound (SE(2)^8 within r_n at n = 10^4 went 0.8x with the
// bounds).
//
// Exact: each answer is the active structure's, which is the oracle's, or
// the oracle's by the same comparisons (a state is skipped only when it is
// surely beyond the bound, and a bounded distance is the distance whenever
// it can matter).

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "nncd/nn/index.hpp"
#include "nncd/nn/k_best.hpp"
#include "nncd/nn/kd_tree.hpp"
#include "nncd/nn/linear.hpp"
#include "nncd/nn/neighbor_sort.hpp"
#include "nncd/nn/scan_bounds.hpp"
#include "nncd/space/euclidean.hpp"

namespace nncd {

template <class S>
inline constexpr bool is_euclidean_l2 = false;
template <int D>
inline constexpr bool is_euclidean_l2<Euclidean<D, Norm::kL2>> = true;

/// Whether a space has an SO(3) atom: auto's scan then compares bounded
/// distances, whose chord sets states aside without an acos.
inline bool has_rotation3(const std::vector<Atom>& atoms) {
  return std::any_of(atoms.begin(), atoms.end(), [](const Atom& a) { return a.kind == AtomKind::kSO3; });
}

/// Whether auto's scan bounds every state first, a chunk at a time
/// (scan_bounds.hpp): in a product with an SO(3) atom, and in R^d under L2.
inline bool scan_bounds_first(const std::vector<Atom>& atoms) {
  const bool lone_l2 = atoms.size() == 1 && atoms[0].kind == AtomKind::kEuclideanL2;
  return (has_rotation3(atoms) && atoms.size() >= 2) || lone_l2;
}

struct AutoOptions {
  int min_tree_size = 150;  // the size of the first trial tree
  int probe_queries = 32;   // the queries a trial tree answers before auto decides
  // A kd-tree node visit, bounded by split planes: this many distance
  // evaluations; bounded by tight boxes (spaces with an SO(3) atom):
  // box_node_cost / (state size + kDistanceSteps) of them (the header).
  double plane_node_cost = 8.7;
  double box_node_cost = 5.9;
  // A state of the scan's bounding pass, in distance evaluations: in a
  // product with an SO(3) atom; in R^d (squared distances, against a
  // distance that is cheap itself).
  double bound_cost = 0.26;
  double l2_bound_cost = 0.36;
  KdTreeOptions tree;  // the kd-tree's own options
};

template <BoxBoundedSpace S>
class AutoIndex final : public NearestNeighbors {
 public:
  AutoIndex(const S& space, const StateStore& store, AutoOptions options = {})
      : AutoIndex(space, space.atoms(), store, options) {}

  /// Whether the scan's key is the squared distance itself (R^d under L2).
  static constexpr bool kKeyIsDistance = is_euclidean_l2<S>;

  std::string name() const override { return "auto"; }
  /// What the kinds of query asked so far have settled on: one name where
  /// they agree ("linear" before any is asked), else each kind's, as in
  /// "nearest:kd_tree,within:linear" (for the run record).
  std::string structure() const override {
    std::string each, common;
    bool agree = true;
    for (NnQuery kind : kDecided) {
      if (!choice(kind).asked) continue;
      const std::string on = structure(kind);
      agree = agree && (common.empty() || common == on);
      common = on;
      if (!each.empty()) each += ',';
      each.append(nn_query_capability(kind)).append(1, ':').append(on);
    }
    if (common.empty()) return linear_.name();
    return agree ? common : each;
  }
  /// The structure a kind of query has settled on: the scan until its trial
  /// tree wins (while on trial the tree answers, but the scan is still what
  /// auto is for it).
  std::string structure(NnQuery kind) const { return choice(kind).on == On::kTree ? "kd_tree" : linear_.name(); }
  /// The size from which a kind's next query starts its trial (0 once it is
  /// on the tree).
  std::size_t next_trial(NnQuery kind) const { return choice(kind).on == On::kTree ? 0 : choice(kind).next_trial; }
  /// Whether a trial tree is answering a kind's queries.
  bool on_trial(NnQuery kind) const { return choice(kind).on == On::kTrial; }
  /// Whether the index keeps a kd-tree, and a scan, of every state.
  bool keeps_tree() const { return tree_ != nullptr; }
  bool keeps_scan() const { return scan_kept_; }

  void build(std::span<const Id> ids) override {
    clear();
    scan_from(ids);
  }
  void insert(Id id) override {
    if (scan_kept_) {
      const std::size_t before = linear_.size();
      linear_.insert(id);
      if (linear_.size() == before) return;  // already indexed
      if (prefilters_) bounds_.push_back(store()[id]);
    }
    if (tree_) tree_->insert(id);
  }
  bool remove(Id id) override {
    if (!scan_kept_) return tree_->remove(id);
    const std::size_t slot = linear_.slot_of(id);
    if (!linear_.remove(id)) return false;
    if (prefilters_) bounds_.swap_remove(slot);  // the same move as the scan's
    if (tree_) tree_->remove(id);
    return true;
  }
  void clear() override {
    tree_.reset();
    scan_kept_ = true;
    for (Choice& c : choices_) {
      c = Choice{};
      c.next_trial = first_trial();
    }
    trial_ = Trial{};
    linear_.clear();
    bounds_.clear();
  }
  std::size_t size() const override { return scan_kept_ ? linear_.size() : tree_->size(); }
  void list(std::vector<Id>& out) const override {
    if (scan_kept_) return linear_.list(out);
    tree_->list(out);
  }

  /// A trial ends early, lost, once the tree has answered this many queries
  /// at over kFarBehind times the scan's price; the next is then at four
  /// times the size, not two (a tree's price falls slowly with n, and a
  /// losing trial's queries cost more than the scan's).
  static constexpr int kFewestProbes = 4;
  static constexpr double kFarBehind = 2.0;

  /// A distance costs about state size + this many steps of a tight-box
  /// node visit's (AutoOptions::box_node_cost).
  static constexpr double kDistanceSteps = 6.0;

  /// Below this many states the scan goes without the lower bounds: their
  /// pass costs more than it saves (NN_Grow at n = 100).
  static constexpr std::size_t kPrefilterSize = 48;

  std::optional<Neighbor> nearest(const double* q) const override {
    constexpr NnQuery kind = NnQuery::kNearest;
    if (tree_answers(kind)) return on_tree(kind, [&](const auto& tree) { return tree.nearest(q); });
    if (bounded_scan_) return scan_nearest(q);
    return counted(linear_, [&](const auto& scan) { return scan.nearest(q); });
  }
  void nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const override {
    constexpr NnQuery kind = NnQuery::kNearestK;
    if (tree_answers(kind)) return on_tree(kind, [&](const auto& tree) { tree.nearest_k(q, k, out); });
    if (bounded_scan_) return scan_nearest_k(q, k, out);
    counted(linear_, [&](const auto& scan) { scan.nearest_k(q, k, out); });
  }
  void within(const double* q, double r, std::vector<Neighbor>& out) const override {
    constexpr NnQuery kind = NnQuery::kWithin;
    if (tree_answers(kind)) return on_tree(kind, [&](const auto& tree) { tree.within(q, r, out); });
    if (bounded_scan_) return scan_within(q, r, out);
    counted(linear_, [&](const auto& scan) { scan.within(q, r, out); });
  }
  void all_pairs_within(double r, std::vector<NeighborPair>& out) const override {
    Choice& c = choice(NnQuery::kAllPairs);
    c.asked = true;
    if (c.on == On::kScan && size() >= c.next_trial) decide_join(r);
    if (c.on == On::kTree) return counted(*tree_, [&](const auto& tree) { tree.all_pairs_within(r, out); });
    keep_scan();
    if (prefilters_) return scan_all_pairs(r, out);
    counted(linear_, [&](const auto& scan) { scan.all_pairs_within(r, out); });
  }

 private:
  // The space's atoms are taken once (a product builds them anew per call,
  // and a planner may make many small indexes).
  AutoIndex(const S& space, const std::vector<Atom>& atoms, const StateStore& store, AutoOptions options)
      : NearestNeighbors(store),
        space_(space),
        options_(options),
        bounded_scan_(has_rotation3(atoms) || scan_bounds_first(atoms)),
        prefilters_(scan_bounds_first(atoms)),
        bound_cost_(has_rotation3(atoms) ? options.bound_cost : options.l2_bound_cost),
        node_cost_(KdTree<S>::uses_tight_boxes(options.tree, atoms)
                       ? options.box_node_cost / (space_.state_size() + kDistanceSteps)
                       : options.plane_node_cost),
        linear_(space_, store),
        bounds_(prefilters_ ? ScanBounds(atoms) : ScanBounds()) {
    if (options_.probe_queries < 1) throw std::invalid_argument("AutoIndex: probe_queries must be >= 1");
    clear();
  }

  // A kind of query's choice (the header): on the scan, on trial, or on the
  // tree for good.
  enum class On { kScan, kTrial, kTree };
  struct Choice {
    On on = On::kScan;
    bool asked = false;
    std::size_t next_trial = 0;  // the size from which its next query joins a trial
  };
  // The trial under way: the kinds that joined it are decided together, on
  // their queries' summed prices.
  struct Trial {
    int left = 0, answered = 0;  // queries to go, and answered
    double tree_work = 0.0, scan_work = 0.0;
    bool under_way() const { return left > 0; }
  };
  // The kinds decided on, in NnQuery's order (their index in choices_).
  static constexpr NnQuery kDecided[] = {NnQuery::kNearest, NnQuery::kNearestK, NnQuery::kWithin, NnQuery::kAllPairs};
  Choice& choice(NnQuery kind) const { return choices_[std::size_t(kind)]; }

  // Whether the scan bounds states first at its present size.
  bool prefilters_now() const { return prefilters_ && size() >= kPrefilterSize; }
  std::size_t first_trial() const { return std::size_t(std::max(1, options_.min_tree_size)); }

  // Whether the tree answers this query of `kind`: it does on the tree and
  // on trial, and the kind joins a trial here (a new one, or one at its
  // start) once the index has grown to its next. Otherwise the scan
  // answers, rebuilt if it was dropped.
  bool tree_answers(NnQuery kind) const {
    Choice& c = choice(kind);
    c.asked = true;
    if (c.on == On::kScan && size() >= c.next_trial && may_join()) join_trial(c);
    if (c.on != On::kScan) return true;
    keep_scan();
    return false;
  }
  // The trial (the header): the tree is built from every state, unless a
  // kind is on one already.
  // A kind joins a trial under way only at its start, before it can end
  // early: a kind asked later is not decided on the others' prices, and
  // waits, scanning, for a trial of its own.
  bool may_join() const { return !trial_.under_way() || trial_.answered < kFewestProbes; }
  void join_trial(Choice& c) const {
    if (!trial_.under_way()) {
      if (!tree_) {
        std::vector<Id> ids;
        list(ids);
        tree_ = std::make_unique<KdTree<S>>(space_, store(), options_.tree);
        tree_->build(ids);
      }
      trial_ = Trial{.left = options_.probe_queries};
    }
    c.on = On::kTrial;
  }
  // What the scan would have paid for a query that reported `reported`
  // states: every state's distance, or where it bounds first, every state's
  // bound and the distances of (at least) the states it reports.
  double scan_price(std::size_t reported) const {
    const double n = double(size());
    return prefilters_now() ? bound_cost_ * n + double(reported) : n;
  }
  double tree_price(const NnStats& work) const {
    return double(work.dist_evals) + node_cost_ * double(work.nodes_visited);
  }
  // Decides every kind on trial: onto the tree for good, or back to the
  // scan until twice (far behind: four times) the size.
  void end_trial() const {
    const bool won = trial_.tree_work < trial_.scan_work;
    const std::size_t next = std::max(first_trial(), (far_behind() ? 4 : 2) * size());
    trial_.left = 0;
    for (Choice& c : choices_) {
      if (c.on != On::kTrial) continue;
      c.on = won ? On::kTree : On::kScan;
      if (!won) c.next_trial = next;
    }
    if (won) {
      if (std::all_of(choices_.begin(), choices_.end(), [](const Choice& k) { return !k.asked || k.on == On::kTree; }))
        drop_scan();
      return;
    }
    keep_scan();
    if (std::none_of(choices_.begin(), choices_.end(), [](const Choice& k) { return k.on == On::kTree; }))
      tree_.reset();
  }
  // A trial tree this far behind the scan is not worth more queries, and
  // not worth another trial before four times the size.
  bool far_behind() const { return trial_.tree_work > kFarBehind * trial_.scan_work; }
  // The scan of every state, once no kind asked answers on it; and back,
  // from the tree's states, when one does again.
  void drop_scan() const {
    scan_kept_ = false;
    linear_.clear();
    bounds_.clear();
  }
  void keep_scan() const {
    if (scan_kept_) return;
    std::vector<Id> ids;
    tree_->list(ids);
    scan_from(ids);
    scan_kept_ = true;
  }
  // The scan of `ids`, with their bounding columns where it bounds first.
  void scan_from(std::span<const Id> ids) const {
    linear_.build(ids);
    if (prefilters_)
      for (Id id : linear_.ids()) bounds_.push_back(store()[id]);
  }
  // A query of `kind` on the tree, priced while that kind is on trial.
  template <class Query>
  decltype(auto) on_tree(NnQuery kind, Query&& query) const {
    if (choice(kind).on != On::kTrial) return counted(*tree_, query);
    // Priced after the query, not in a destructor: ending the trial may
    // rebuild the scan, which allocates.
    const NnStats before = stats_;
    if constexpr (std::is_void_v<std::invoke_result_t<Query&, const KdTree<S>&>>) {
      counted(*tree_, query);
      price_trial_query(before);
    } else {
      auto answer = counted(*tree_, query);
      price_trial_query(before);
      return answer;
    }
  }
  // Adds a trial query's work since `before` to both prices; ends the trial
  // after its last query, or early where the tree is far behind.
  void price_trial_query(const NnStats& before) const {
    const NnStats work{stats_.dist_evals - before.dist_evals, stats_.nodes_visited - before.nodes_visited,
                       stats_.reported - before.reported};
    trial_.tree_work += tree_price(work);
    trial_.scan_work += scan_price(work.reported);
    --trial_.left;
    ++trial_.answered;
    if (trial_.left == 0 || (trial_.answered >= kFewestProbes && far_behind())) end_trial();
  }
  // Joins the self-join to a trial and ends it on radius queries at indexed
  // states, spread over the index's order: the join's own decision (with
  // that of any kind on the same trial).
  void decide_join(double r) const {
    Choice& c = choice(NnQuery::kAllPairs);
    if (!may_join()) end_trial();  // the kinds on it are decided on what they answered
    join_trial(c);
    std::vector<Id> ids;
    list(ids);
    std::vector<Neighbor> probe;
    const std::size_t probes = std::min<std::size_t>(trial_.left, ids.size());
    for (std::size_t j = 0; j < probes && c.on == On::kTrial; ++j)
      on_tree(NnQuery::kAllPairs,
              [&](const auto& tree) { tree.within(store()[ids[j * ids.size() / probes]], r, probe); });
    if (c.on == On::kTrial) end_trial();
  }

  // `query` on the inner index, called through its final type (no second
  // virtual call), its work then counted as this index's. The inner index
  // is this object's own member, never a const object.
  template <class Index, class Query>
  decltype(auto) counted(Index& index, Query&& query) const {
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

  // The linear scan, skipping states surely beyond bound() (the header):
  // visit(id, d, b) for each state whose bounded distance d against the
  // bound b was computed. Returns how many were.
  // `first`: the scan starts at that slot (the self-join's later states).
  template <class Bound, class Visit>
  std::size_t scan(const double* q, Bound&& bound, Visit&& visit, std::size_t first = 0) const {
    const std::span<const Id> ids = linear_.ids();
    const bool prefilter = prefilters_now();
    double lower[ScanBounds::kChunk];
    std::size_t evaluated = 0;
    // The bound changes only in visit(): its key limit is taken anew there.
    double b = bound();
    double limit = prefilter ? bounds_.limit(b) : 0.0;
    const auto evaluate = [&](std::size_t slot) {
      ++evaluated;
      const Id id = ids[slot];
      visit(id, space_.distance_within(q, store()[id], b), b);
      b = bound();
      if (prefilter) limit = bounds_.limit(b);
    };
    // In R^d the key is the distance's own sum of squares, term for term
    // (scan_bounds.cpp; tests/test_nn_auto.cpp checks it bit for bit): its
    // root is the distance, and the store is not read at all.
    const auto evaluate_key = [&](std::size_t slot, double key) {
      ++evaluated;
      visit(ids[slot], std::sqrt(key), b);
      b = bound();
      limit = bounds_.limit(b);
    };
    for (std::size_t start = first; start < ids.size(); start += ScanBounds::kChunk) {
      const std::size_t n = std::min(ScanBounds::kChunk, ids.size() - start);
      if (!prefilter) {
        for (std::size_t j = 0; j < n; ++j) evaluate(start + j);
        continue;
      }
      bounds_.chunk_bounds(q, start, n, lower);
      // The states within the limit as it stood before the chunk, in order;
      // each is checked again against the limit as the visits tighten it.
      std::uint64_t kept = ScanBounds::at_most(lower, n, limit);
      if constexpr (kKeyIsDistance) {
        for (; kept != 0; kept &= kept - 1) {
          const std::size_t j = std::size_t(std::countr_zero(kept));
          if (lower[j] <= limit) evaluate_key(start + j, lower[j]);
        }
        continue;
      }
      // The kept states' rows are fetched together first: in a store past
      // the caches each would be a miss of its own, one at a time
      // (NN_Within R^32 at 10^5 states, 10% kept: 1.8x slower unfetched).
      for (std::uint64_t k = kept; k != 0; k &= k - 1) prefetch_row(store()[ids[start + std::countr_zero(k)]]);
      for (; kept != 0; kept &= kept - 1) {
        const std::size_t j = std::size_t(std::countr_zero(kept));
        if (lower[j] <= limit) evaluate(start + j);
      }
    }
    return evaluated;
  }

  void prefetch_row(const double* row) const {
    const std::size_t bytes = std::size_t(space_.state_size()) * sizeof(double);
    for (std::size_t at = 0; at < bytes; at += 64) __builtin_prefetch(reinterpret_cast<const char*>(row) + at);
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
    sort_closest_first(out);
    stats_.reported += out.size();
  }

  // LinearIndex's self-join through scan(): each state against every later
  // one, so only the pairs the bounds leave within r get their exact
  // distance. The same pairs, in the same order, as the plain self-join
  // (distance_within is the distance up to its bound). Only where the scans
  // prefilter: on SE(2) and SO(2) products the plain join is faster
  // (SE(2)^8 0.87x), since their bound is the distance itself; in R^d the
  // squared keys, with no root, pay (NN_AllPairs R^6-R^16 at 10^4 states
  // 1.7-3.0x, docs/PERFORMANCE.md "Batch planners").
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

  S space_;
  AutoOptions options_;
  bool bounded_scan_;  // the space has an SO(3) atom, or its scan bounds states first
  bool prefilters_;    // scan_bounds_first()
  double bound_cost_;  // a state of the bounding pass, in distance evaluations
  double node_cost_;   // the trial tree's node visit, in distance evaluations
  // The choices change as queries are answered, and queries are const (one
  // thread per index, as for every index's stats).
  mutable std::array<Choice, std::size(kDecided)> choices_;
  mutable Trial trial_;
  mutable bool scan_kept_ = true;  // linear_ holds every state (else tree_ does)
  mutable LinearIndex<S> linear_;
  mutable ScanBounds bounds_;                // the scanned states by coordinate, in linear_'s order
  mutable std::unique_ptr<KdTree<S>> tree_;  // while a kind is on it or on trial
};

}  // namespace nncd
