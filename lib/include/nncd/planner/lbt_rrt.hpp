#pragma once
// LBT-RRT (Salzman and Halperin, "Asymptotically near-optimal RRT for fast,
// high-quality motion planning", IEEE T-RO 2016), as OMPL 1.5.2's LBTRRT
// runs it, so that counts compare with OMPL's.
//
//   lbt_rrt(space, start, goal, nn, store, cd, lp, options, time_graph)
//
// Arguments as rrt_star() (rrt_star.hpp). Two structures share the vertex
// set: the lower-bound graph G_lb (tree_lower_bound.hpp: directed edges
// added WITHOUT LP, with shortest-path costs lb(v) from the start, kept up
// to date dynamically) and the approximation tree T_apx (a CostTree whose
// every edge passed LP, costs apx(v)). The invariant is
// apx(v) <= (1 + epsilon) lb(v) for every vertex (epsilon = options.epsilon,
// OMPL's default 0.4), so the tree path to the goal is within 1 + epsilon
// of the shortest path in G_lb, itself a lower bound on the RRG's optimum.
// Each iteration, after polling the time limit:
//
//  1. Extend as RRT* does (tree.hpp): sample, NN, steer, LP-A from the
//     nearest vertex x to the new state (with kSeparate, CD on it first).
//     Stop when either fails.
//  2. Neighbours under the rule at n = |V| + 1 (as RRT*, queried before the
//     new vertex v is indexed), sorted by lb(u) + rho(u, v) (OMPL's
//     IsLessThan; ties by vertex).
//  3. Insert v: T_apx parent x; G_lb edge x -> v.
//  4. Rewiring part (i): unless x is already the first of the sorted
//     neighbours, consider_edge(u, v) for every neighbour u (x's edge is in
//     G_lb already; OMPL adds it a second time, which changes nothing).
//  5. Rewiring part (ii): consider_edge(v, u) for every neighbour u.
//
// consider_edge(p, c) (OMPL's considerEdge): when the edge would make c
// inconsistent (apx(c) > (1 + epsilon)(lb(p) + rho)), LP-B on p -> c first and
// drop the edge if invalid. Then add p -> c to G_lb; the vertices whose lb
// fell and that became inconsistent are processed by increasing lb: one
// still inconsistent has its G_lb shortest-path parent q checked with LP-B
// (q -> m); valid, q becomes its T_apx parent (the apx change propagates to
// its T_apx subtree); invalid, q -> m and m -> q leave G_lb and the vertices
// whose lb changed are queued again when inconsistent. Every G_lb and T_apx
// update, with the re-queuing it causes, runs inside time_graph (one call
// per update); LP never does.
//
// LP-A: the one extension per iteration. LP-B: consider_edge and the
// consistency procedure. CD: start, goal (with kSeparate, then once per
// iteration whose steer produced a state). The goal is reached as in RRT*
// (tree.hpp); apx of the goal only falls (anytime).
//
// Result: the T_apx path to the goal vertex; vertices: tree vertices;
// edges: T_apx edges (vertices - 1; G_lb's are in the planner's
// lower_bound()); radius or k as last used. Not solved when start or goal
// is invalid. Deterministic for a seed and an exact index backend.

#include <algorithm>
#include <set>
#include <utility>
#include <vector>

#include "nncd/core/registry.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/planner/tree.hpp"
#include "nncd/planner/tree_lower_bound.hpp"

namespace nncd {

namespace detail {

/// The planner's state, exposed for tests (both structures after run()).
template <Space S, class Cd, class Lp>
class LbtRrt {
 public:
  LbtRrt(const S& space, const std::vector<double>& start, const std::vector<double>& goal, NearestNeighbors& nn,
         StateStore& store, Cd& cd, Lp& lp, const PlannerOptions& options)
      : start_(start),
        cd_(cd),
        lp_(lp),
        options_(options),
        factor_(1.0 + options.epsilon),
        growth_(space, start, goal, nn, store, options) {
    if (!(options.epsilon >= 0)) throw InputError("lbt_rrt: epsilon must be >= 0");
  }

  template <class GraphTimer>
  PlannerResult run(GraphTimer&& time_graph) {
    PlannerResult result;
    const Deadline deadline(options_.time_limit_s);
    if (!growth_.add_start(start_, cd_)) return result;
    apx_.add_root();
    lb_.add_vertex();
    key_.push_back(0.0);
    const std::size_t iterations = tree_iterations(options_);
    Extension extension;
    for (std::size_t i = 0; i < iterations && !deadline.passed(); ++i) {
      if (!growth_.extend(cd_, lp_, extension)) continue;
      growth_.neighbors(extension, near_);
      sort_by_lower_bound();
      const TreeVertex v = growth_.insert_extension(extension);
      time_graph([&] {
        apx_.add_child(extension.nearest, extension.distance);
        lb_.add_vertex();
        key_.push_back(0.0);
        lb_.add_edge(extension.nearest, v, extension.distance, affected_);
      });
      if (!near_.empty() && near_.front().id != extension.nearest)
        for (const Neighbor& u : near_)
          if (u.id != extension.nearest) consider_edge(u.id, v, u.distance, time_graph);
      for (const Neighbor& u : near_) consider_edge(v, u.id, u.distance, time_graph);
    }
    growth_.write_result(apx_, result);
    return result;
  }

  const CostTree& approximation() const { return apx_; }
  const DynamicShortestPaths& lower_bound() const { return lb_; }
  const TreeGrowth<S>& growth() const { return growth_; }

 private:
  bool consistent(TreeVertex v) const { return apx_.cost(v) <= factor_ * lb_.distance(v); }

  // OMPL's IsLessThan: by lb(u) + rho(u, v), ties by vertex.
  void sort_by_lower_bound() {
    std::sort(near_.begin(), near_.end(), [&](const Neighbor& a, const Neighbor& b) {
      const double ca = lb_.distance(a.id) + a.distance, cb = lb_.distance(b.id) + b.distance;
      return ca < cb || (ca == cb && a.id < b.id);
    });
  }

  template <class GraphTimer>
  void consider_edge(TreeVertex p, TreeVertex c, double weight, GraphTimer& time_graph) {
    // Check first when the edge is bound to break c's invariant: it saves
    // adding the edge and removing it again (OMPL's optimization).
    if (apx_.cost(c) > factor_ * (lb_.distance(p) + weight) &&
        !lp_.valid_motion(growth_.state(p), growth_.state(c), MotionLabel::kB))
      return;
    time_graph([&] {
      lb_.add_edge(p, c, weight, affected_);
      queue_.clear();
      for (TreeVertex a : affected_) enqueue_if_inconsistent(a);
    });
    restore_consistency(time_graph);
  }

  // The consistency procedure of consider_edge (header comment).
  template <class GraphTimer>
  void restore_consistency(GraphTimer& time_graph) {
    while (!queue_.empty()) {
      const TreeVertex m = queue_.begin()->second;
      queue_.erase(queue_.begin());
      if (consistent(m)) continue;  // a cheaper T_apx ancestor was fixed
      const TreeVertex q = lb_.parent(m);
      if (lp_.valid_motion(growth_.state(q), growth_.state(m), MotionLabel::kB)) {
        time_graph([&] { apx_.reparent(m, q, lb_.parent_weight(m)); });
        continue;
      }
      time_graph([&] {
        lb_.remove_edge(q, m, affected_);
        for (TreeVertex a : affected_) {
          queue_.erase({key_[a], a});
          enqueue_if_inconsistent(a);
        }
        lb_.remove_edge(m, q, affected_);  // the opposite edge is as invalid
        for (TreeVertex a : affected_) {
          queue_.erase({key_[a], a});
          enqueue_if_inconsistent(a);
        }
      });
    }
  }

  // The queue is keyed by lb at insertion (key_), so an entry can be found
  // and erased after lb changes.
  void enqueue_if_inconsistent(TreeVertex a) {
    if (consistent(a)) return;
    key_[a] = lb_.distance(a);
    queue_.insert({key_[a], a});
  }

  const std::vector<double>& start_;
  Cd& cd_;
  Lp& lp_;
  const PlannerOptions& options_;
  double factor_;  // 1 + epsilon
  TreeGrowth<S> growth_;
  CostTree apx_;
  DynamicShortestPaths lb_;
  std::vector<Neighbor> near_;  // the new vertex's neighbours, ids as tree vertices
  std::vector<TreeVertex> affected_;
  std::set<std::pair<double, TreeVertex>> queue_;  // inconsistent vertices by lb, ties by vertex
  std::vector<double> key_;                        // per vertex; erasing (key_[a], a) when a is not queued is a no-op
};

}  // namespace detail

template <Space S, class Cd, class Lp, class GraphTimer>
PlannerResult lbt_rrt(const S& space, const std::vector<double>& start, const std::vector<double>& goal,
                      NearestNeighbors& nn, StateStore& store, Cd& cd, Lp& lp, const PlannerOptions& options,
                      GraphTimer&& time_graph) {
  detail::LbtRrt<S, Cd, Lp> planner(space, start, goal, nn, store, cd, lp, options);
  return planner.run(time_graph);
}

/// lbt_rrt in the planner registry (planner/registry.hpp).
struct LbtRrtPlanner {
  static constexpr const char* name = "lbt_rrt";
  static ComponentInfo info() {
    return {name, "LBT-RRT as OMPL 1.5's LBTRRT runs it (near-optimal, lower-bound tree)", {"tree"}, {}};
  }
  template <class... Args>
  static PlannerResult run(Args&&... args) {
    return lbt_rrt(std::forward<Args>(args)...);
  }
};

}  // namespace nncd
