#pragma once
// What RRT* and LBT-RRT share (rrt_star.hpp, lbt_rrt.hpp): the tree of
// cost-to-come with reparenting, and the RRT loop around it.
//
//  * CostTree: vertices 0 .. size() - 1 (vertex v is store id base + v), the
//    start is vertex 0 and the root. Each vertex keeps its parent, the cost
//    of the edge to it and its cost-to-come; reparent() moves a subtree and
//    propagates the change of cost to every descendant (OMPL's
//    updateChildCosts: cost = parent cost + edge cost, recomputed, so that
//    costs never drift from the sums along the tree).
//  * TreeGrowth: one RRT extension per iteration, as OMPL's RRTstar and
//    LBTRRT do it: draw the goal with probability goal_bias (one
//    uniform01() per iteration, then the goal or space.sample()), find the
//    nearest tree state (NN), steer towards the target by at most `range`
//    (interpolate), then LP-A from the nearest state to the new state, which
//    checks the new state first (options.new_state_check kInMotion, OMPL's
//    order); with kSeparate, a CD call on the new state comes first and
//    LP-A runs only when it is valid. A target at distance 0 from its
//    nearest state (the goal drawn again once it is a vertex) is skipped
//    before any check: OMPL's LBTRRT does the same; RRTstar would add a
//    duplicate zero-length vertex.
//  * The goal. Our problems give a goal state, and OMPL's GoalState is
//    satisfied only by it (to its tiny threshold), so the goal is reached
//    when an extension ends exactly on it, which goal bias produces as soon
//    as the goal is within range of a tree state that sees it. That vertex
//    is the goal vertex; it is unique (the goal is then its own nearest
//    tree state, at distance 0, so the goal is never steered to again), and
//    rewiring keeps lowering its cost. The path is the tree path to it, so
//    it starts exactly at the start and ends exactly at the goal.
//  * n and the neighbours. The neighbours of a new state are queried before
//    it is inserted (so it is not among them), under the rule at n = tree
//    size + 1, the tree with the new vertex: OMPL's card = |V| + 1 (the
//    largest n is iterations + 1, the ConnectionSchedule's n_max). R-NN uses
//    min(r_n, range) as OMPL's RRTstar does (r = min(maxDistance_, r_rrg
//    (log n / n)^(1/d))): no neighbour is farther than a step; with the
//    Sec. 5.3 heuristic the projected radius is clamped the same way.
//    K-NN asks for k_n (the index returns min(k_n, |V|)).

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "nncd/core/error.hpp"
#include "nncd/core/rng.hpp"
#include "nncd/nn/index.hpp"
#include "nncd/nn/state_store.hpp"
#include "nncd/planner/connection.hpp"
#include "nncd/planner/deadline.hpp"
#include "nncd/planner/options.hpp"
#include "nncd/planner/result.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

using TreeVertex = std::uint32_t;
inline constexpr TreeVertex kNoTreeVertex = std::numeric_limits<TreeVertex>::max();

/// A tree of cost-to-come rooted at vertex 0.
class CostTree {
 public:
  TreeVertex add_root() { return add(kNoTreeVertex, 0.0, 0.0); }

  TreeVertex add_child(TreeVertex parent, double edge_cost) {
    const TreeVertex v = add(parent, edge_cost, cost_[parent] + edge_cost);
    children_[parent].push_back(v);
    return v;
  }

  /// Makes `parent` v's parent through an edge of `edge_cost` and updates
  /// the cost of v's subtree. `parent` must not be in that subtree (callers
  /// reparent only to a strictly cheaper cost, which no descendant offers).
  void reparent(TreeVertex v, TreeVertex parent, double edge_cost) {
    std::vector<TreeVertex>& siblings = children_[parent_[v]];
    siblings.erase(std::find(siblings.begin(), siblings.end(), v));
    parent_[v] = parent;
    edge_cost_[v] = edge_cost;
    children_[parent].push_back(v);
    propagate(v);
  }

  std::size_t size() const { return parent_.size(); }
  double cost(TreeVertex v) const { return cost_[v]; }
  double edge_cost(TreeVertex v) const { return edge_cost_[v]; }
  TreeVertex parent(TreeVertex v) const { return parent_[v]; }
  const std::vector<TreeVertex>& children(TreeVertex v) const { return children_[v]; }

  /// The vertices from the root to v.
  std::vector<TreeVertex> path_to(TreeVertex v) const {
    std::vector<TreeVertex> path;
    for (; v != kNoTreeVertex; v = parent_[v]) path.push_back(v);
    std::reverse(path.begin(), path.end());
    return path;
  }

 private:
  TreeVertex add(TreeVertex parent, double edge_cost, double cost) {
    const auto v = static_cast<TreeVertex>(parent_.size());
    parent_.push_back(parent);
    edge_cost_.push_back(edge_cost);
    cost_.push_back(cost);
    children_.emplace_back();
    return v;
  }

  // Iterative: a rewired subtree can be as deep as the tree.
  void propagate(TreeVertex v) {
    cost_[v] = cost_[parent_[v]] + edge_cost_[v];
    stack_.assign(children_[v].begin(), children_[v].end());
    while (!stack_.empty()) {
      const TreeVertex u = stack_.back();
      stack_.pop_back();
      cost_[u] = cost_[parent_[u]] + edge_cost_[u];
      stack_.insert(stack_.end(), children_[u].begin(), children_[u].end());
    }
  }

  std::vector<TreeVertex> parent_;
  std::vector<double> edge_cost_, cost_;
  std::vector<std::vector<TreeVertex>> children_;
  std::vector<TreeVertex> stack_;
};

/// Iterations an incremental planner runs: options.iterations, or when it
/// is 0 options.samples, so that "n" means the same for every planner.
inline std::size_t tree_iterations(const PlannerOptions& options) {
  return options.iterations > 0 ? options.iterations : options.samples;
}

/// The steering range: options.range, or OMPL's default 0.2 x extent.
template <Space S>
double tree_range(const S& space, const PlannerOptions& options) {
  return options.range > 0 ? options.range : 0.2 * space.extent();
}

/// The rule at n tree vertices, the R-NN radius clamped to the range (see
/// the header comment); the query radius keeps the projection's slack.
inline ConnectionRule tree_rule(const ConnectionSchedule& schedule, std::size_t n, double range) {
  ConnectionRule rule = schedule.at(n);
  if (rule.connection != Connection::kKNearest && rule.radius > range) {
    rule.query_radius -= rule.radius - range;
    rule.radius = range;
  }
  return rule;
}

/// One successful extension: a new state, LP-A-valid from its nearest tree
/// vertex, not yet in the tree.
struct Extension {
  TreeVertex nearest = kNoTreeVertex;
  double distance = 0.0;          // from the nearest vertex to the new state
  const double* state = nullptr;  // TreeGrowth's scratch, valid until the next extend()
};

/// The RRT extension step and the bookkeeping of tree vertices in the store
/// and the index (see the header comment).
template <Space S>
class TreeGrowth {
 public:
  TreeGrowth(const S& space, const std::vector<double>& start, const std::vector<double>& goal, NearestNeighbors& nn,
             StateStore& store, const PlannerOptions& options)
      : space_(space),
        goal_(goal),
        nn_(nn),
        store_(store),
        rng_(options.seed),
        range_(tree_range(space, options)),
        goal_bias_(options.goal_bias),
        separate_check_(options.new_state_check == NewStateCheck::kSeparate),
        schedule_(space, options, tree_iterations(options) + 1),
        target_(static_cast<std::size_t>(space.state_size())),
        steered_(target_.size()) {
    const auto size = static_cast<std::size_t>(space.state_size());
    if (start.size() != size || goal.size() != size)
      throw InputError(
          std::string("planner: start and goal need ").append(std::to_string(size)).append(" values each"));
    if (store.state_size() != space.state_size())
      throw InputError("planner: the state store's state size does not match the space");
    if (!(range_ > 0)) throw InputError("planner: the steering range must be positive");
    base_ = static_cast<Id>(store.size());
  }

  /// CD on start and goal (one call each, start first); when both are
  /// valid, the start becomes vertex 0. False when either is invalid.
  template <class Cd>
  bool add_start(const std::vector<double>& start, Cd& cd) {
    if (!cd.valid(start.data()) || !cd.valid(goal_.data())) return false;
    insert(start.data());
    if (start == goal_) goal_vertex_ = 0;  // nothing to plan; the goal is never steered to
    return true;
  }

  /// Sample, nearest, steer, [CD,] LP-A (the header comment). False when the
  /// iteration produced nothing: a zero-length steer, CD or LP-A invalid.
  template <class Cd, class Lp>
  bool extend(Cd& cd, Lp& lp, Extension& out) {
    const bool to_goal = rng_.uniform01() < goal_bias_;
    if (to_goal)
      std::copy(goal_.begin(), goal_.end(), target_.begin());
    else
      space_.sample(rng_, target_.data());
    const std::optional<Neighbor> nearest = nn_.nearest(target_.data());
    const double d = nearest->distance;
    if (d == 0.0) return false;
    const double* from = store_[nearest->id];
    if (d > range_)
      space_.interpolate(from, target_.data(), range_ / d, steered_.data());
    else
      steered_ = target_;
    if (separate_check_ && !cd.valid(static_cast<const double*>(steered_.data()))) return false;
    if (!lp.valid_motion(from, steered_.data(), MotionLabel::kA)) return false;
    out.nearest = vertex(nearest->id);
    out.distance = d > range_ ? space_.distance(from, steered_.data()) : d;
    out.state = steered_.data();
    return true;
  }

  /// The rule for the new state's neighbours (n = vertices + 1), kept as
  /// the last used for the result.
  const ConnectionRule& rule_for_new_vertex() {
    last_rule_ = tree_rule(schedule_, vertices() + 1, range_);
    return last_rule_;
  }

  /// Neighbours of the extension's state under the rule, as tree vertices
  /// with their distances (the edge costs).
  void neighbors(const Extension& e, std::vector<Neighbor>& out) {
    connection_neighbors(nn_, e.state, rule_for_new_vertex(), out);
    for (Neighbor& nb : out) nb.id = vertex(nb.id);
  }

  /// Adds the extension's state to the store and the index; returns its
  /// vertex (the next one) and notes whether it is the goal.
  TreeVertex insert_extension(const Extension& e) {
    const TreeVertex v = insert(e.state);
    if (goal_vertex_ == kNoTreeVertex && std::equal(goal_.begin(), goal_.end(), e.state)) goal_vertex_ = v;
    return v;
  }

  std::size_t vertices() const { return store_.size() - base_; }
  const double* state(TreeVertex v) const { return store_[base_ + v]; }
  TreeVertex goal_vertex() const { return goal_vertex_; }
  double range() const { return range_; }
  const ConnectionRule& last_rule() const { return last_rule_; }

  /// solved, path and cost from `tree` (when the goal is a vertex), sizes
  /// and the last rule.
  void write_result(const CostTree& tree, PlannerResult& result) const {
    result.vertices = vertices();
    result.edges = vertices() > 0 ? vertices() - 1 : 0;
    result.radius = last_rule_.radius;
    result.k = last_rule_.k;
    if (goal_vertex_ == kNoTreeVertex) return;
    result.solved = true;
    result.cost = tree.cost(goal_vertex_);
    result.path.clear();
    const auto size = static_cast<std::size_t>(store_.state_size());
    for (TreeVertex v : tree.path_to(goal_vertex_)) result.path.emplace_back(state(v), state(v) + size);
  }

 private:
  TreeVertex vertex(Id id) const { return static_cast<TreeVertex>(id - base_); }

  TreeVertex insert(const double* s) {
    const Id id = store_.add(s);
    nn_.insert(id);
    return vertex(id);
  }

  const S& space_;
  const std::vector<double>& goal_;
  NearestNeighbors& nn_;
  StateStore& store_;
  Rng rng_;
  double range_;
  double goal_bias_;
  bool separate_check_;
  ConnectionSchedule schedule_;
  ConnectionRule last_rule_;
  Id base_ = 0;
  TreeVertex goal_vertex_ = kNoTreeVertex;
  std::vector<double> target_, steered_;
};

}  // namespace nncd
