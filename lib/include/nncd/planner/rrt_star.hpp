#pragma once
// RRT* (Karaman and Frazzoli 2011), as OMPL 1.5.2's RRTstar runs it by
// default (delayed collision checking, a symmetric metric, no pruning, no
// informed sampling), so that counts compare with OMPL's.
//
//   rrt_star(space, start, goal, nn, store, cd, lp, options, time_graph)
//
// Arguments as sprm_star() (sprm_star.hpp); the tree's states are added to
// `store` (vertex v is store id base + v, the start vertex 0) and inserted
// into `nn` one by one. Iterations: options.iterations, or options.samples
// when it is 0 (tree.hpp). Each iteration, after polling the time limit:
//
//  1. Extend (tree.hpp): goal with probability goal_bias, else a uniform
//     sample; NN to the nearest vertex; steer by at most `range`; LP-A from
//     the nearest state to it (lp.valid_motion(nearest, new, kA)), which
//     checks the new state first, as OMPL; with options.new_state_check
//     kSeparate, a CD call on the new state (cd.valid) before LP-A. Stop
//     here when either fails.
//  2. Neighbours: connection_neighbors() under the rule at n = |V| + 1
//     (R-NN radius min(r_n, range), as OMPL; K-NN k_n), queried before the
//     new state is indexed, so it is not among them.
//  3. Choose the parent (OMPL's delayCC): the neighbours cheaper than the
//     nearest vertex's cost-to-come + distance are sorted by that cost
//     (ties by vertex) and checked in order with LP-A (neighbour -> new)
//     until one is valid; none valid keeps the nearest vertex. OMPL sorts
//     every neighbour and stops at the nearest vertex when it is reached
//     unchecked; that is the same calls, except that OMPL would pick a
//     costlier valid neighbour when R-NN leaves the nearest vertex out.
//  4. Insert the new vertex (store, nn, tree).
//  5. Rewire: every neighbour u but the parent that the new vertex v
//     reaches cheaper (cost(v) + rho(v, u) < cost(u)) is checked with LP-B
//     (v -> u); when valid, u's parent becomes v and the cost change is
//     propagated to u's descendants inside time_graph (one call per
//     rewire). No edge is checked twice: a candidate step 3 checked has
//     cost(u) + rho <= cost(v), so it cannot qualify (which is why OMPL's
//     validity cache for symmetric spaces never answers for path length).
//
// The goal is reached when an extension ends exactly on it (tree.hpp); its
// cost only falls afterwards (anytime). CD: start, goal (and with kSeparate
// once per iteration whose steer produced a state). LP-A: one extension per
// such iteration (kSeparate: per one whose state CD found valid) + the parent
// candidates of each new vertex, before it is inserted. LP-B: rewiring, after.
//
// Result: the tree path to the goal vertex at the end (solved when the goal
// is a vertex); vertices: tree vertices, start and goal included; edges:
// tree edges (vertices - 1); radius (R-NN, clamped) or k (K-NN) as last
// used. Not solved when start or goal is invalid. Deterministic for a seed
// and an exact index backend.

#include <algorithm>
#include <utility>
#include <vector>

#include "nncd/core/registry.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/planner/tree.hpp"

namespace nncd {

namespace detail {

/// The planner's state, exposed for tests (the tree after run()).
template <Space S, class Cd, class Lp>
class RrtStar {
 public:
  RrtStar(const S& space, const std::vector<double>& start, const std::vector<double>& goal, NearestNeighbors& nn,
          StateStore& store, Cd& cd, Lp& lp, const PlannerOptions& options)
      : start_(start), cd_(cd), lp_(lp), options_(options), growth_(space, start, goal, nn, store, options) {}

  template <class GraphTimer>
  PlannerResult run(GraphTimer&& time_graph) {
    PlannerResult result;
    const Deadline deadline(options_.time_limit_s);
    if (!growth_.add_start(start_, cd_)) return result;
    tree_.add_root();
    const std::size_t iterations = tree_iterations(options_);
    Extension extension;
    for (std::size_t i = 0; i < iterations && !deadline.passed(); ++i) {
      if (!growth_.extend(cd_, lp_, extension)) continue;
      growth_.neighbors(extension, near_);
      double edge_cost = 0.0;
      const TreeVertex parent = choose_parent(extension, edge_cost);
      const TreeVertex v = growth_.insert_extension(extension);
      tree_.add_child(parent, edge_cost);
      rewire(v, time_graph);
    }
    growth_.write_result(tree_, result);
    return result;
  }

  const CostTree& tree() const { return tree_; }
  const TreeGrowth<S>& growth() const { return growth_; }

 private:
  struct Candidate {
    double cost;
    std::size_t index;  // into near_
    TreeVertex vertex;
  };

  // Step 3 of the header comment.
  TreeVertex choose_parent(const Extension& e, double& edge_cost) {
    const double via_nearest = tree_.cost(e.nearest) + e.distance;
    candidates_.clear();
    for (std::size_t i = 0; i < near_.size(); ++i) {
      const double cost = tree_.cost(near_[i].id) + near_[i].distance;
      if (cost < via_nearest) candidates_.push_back({cost, i, near_[i].id});
    }
    std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
      return a.cost < b.cost || (a.cost == b.cost && a.vertex < b.vertex);
    });
    for (const Candidate& c : candidates_) {
      if (lp_.valid_motion(growth_.state(c.vertex), e.state, MotionLabel::kA)) {
        edge_cost = near_[c.index].distance;
        return c.vertex;
      }
    }
    edge_cost = e.distance;
    return e.nearest;
  }

  // Step 5 of the header comment.
  template <class GraphTimer>
  void rewire(TreeVertex v, GraphTimer& time_graph) {
    const TreeVertex parent = tree_.parent(v);
    for (std::size_t i = 0; i < near_.size(); ++i) {
      const TreeVertex u = near_[i].id;
      if (u == parent) continue;
      if (!(tree_.cost(v) + near_[i].distance < tree_.cost(u))) continue;
      if (!lp_.valid_motion(growth_.state(v), growth_.state(u), MotionLabel::kB)) continue;
      time_graph([&] { tree_.reparent(u, v, near_[i].distance); });
    }
  }

  const std::vector<double>& start_;
  Cd& cd_;
  Lp& lp_;
  const PlannerOptions& options_;
  TreeGrowth<S> growth_;
  CostTree tree_;
  std::vector<Neighbor> near_;  // the new vertex's neighbours, ids as tree vertices
  std::vector<Candidate> candidates_;
};

}  // namespace detail

template <Space S, class Cd, class Lp, class GraphTimer>
PlannerResult rrt_star(const S& space, const std::vector<double>& start, const std::vector<double>& goal,
                       NearestNeighbors& nn, StateStore& store, Cd& cd, Lp& lp, const PlannerOptions& options,
                       GraphTimer&& time_graph) {
  detail::RrtStar<S, Cd, Lp> planner(space, start, goal, nn, store, cd, lp, options);
  return planner.run(time_graph);
}

/// rrt_star in the planner registry (planner/registry.hpp).
struct RrtStarPlanner {
  static constexpr const char* name = "rrt_star";
  static ComponentInfo info() {
    return {name, "RRT* as OMPL 1.5's RRTstar runs it (delayed collision checking)", {"tree"}, {}};
  }
  template <class... Args>
  static PlannerResult run(Args&&... args) {
    return rrt_star(std::forward<Args>(args)...);
  }
};

}  // namespace nncd
