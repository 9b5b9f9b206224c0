#pragma once
// FMT*, the fast marching tree (Janson, Schmerling, Clark and Pavone, IJRR
// 2015, Alg. 2; OMPL's geometric::FMT): a batch of uniform samples, then a
// lazy dynamic-programming expansion from the start that grows a tree
// outwards in order of cost-to-come, calling LP only on the one cheapest
// connection of each vertex it reaches (fmt_expansion.hpp).
//
//   fmt_star(space, start, goal, nn, store, cd, lp, options, time_graph)
//
// Arguments as sprm_star() (sprm_star.hpp). Primitive calls:
//  * CD: cd.valid() on start and goal, then exactly once per sample
//    (sample_batch_vertices(): the same vertices as sPRM* and Lazy-sPRM*
//    for the same seed and options).
//  * NN: one build() over the vertices. R-NN (the batch rule, projected
//    for rnn-heuristic), by default (options.neighborhoods auto or
//    per-vertex): each vertex's neighbourhood is queried at most once, when
//    the expansion first needs it, and cached (as OMPL's saveNeighborhood;
//    nn.within), so vertices the expansion never reaches are never queried
//    (capability "nn_on_demand"). With all-pairs: one AP call
//    (nn.all_pairs_within) at the first need, the paper's count for FMT*,
//    which pays only when the expansion reaches most vertices. K-NN: the
//    vertex's own k nearest, per vertex as above (nn.nearest_k; directed,
//    as OMPL's nearestK -- see FmtNeighborhoods).
//  * LP: lp.valid_motion(state y, state x, MotionLabel::kPlain), y the
//    cheapest open tree vertex near x and x the vertex joining the tree: at
//    most one call per (y, x) pair, at most one valid call per vertex
//    (fmt_expansion.hpp lists the bounds).
//  * time_graph is not called: the only graph work is the expansion's heap,
//    interleaved with every LP and NN call, and timing each heap operation
//    would cost more than the operation. A profiler attributes it to "other".
//
// Radius. r_n of Eq. 1 at n = the batch's vertices (start and goal
// included), via ConnectionSchedule/batch_rule like sPRM*. OMPL's FMT uses
// the same formula, 2 m (1/d)^(1/d) (mu / zeta_d)^(1/d) (log n / n)^(1/d),
// with its radiusMultiplier m (default 1.1) in the place of eta and n its
// vertex count (samples + start + goal): OMPL's FMT at multiplier m is ours
// at options.eta = m. K-NN: k = min(k_n, n - 1), k_n = ceil(e (1 + 1/d)
// log n) as every planner here; OMPL's FMT (whose default is K-NN) uses its
// own k = ceil((2 m)^d (e / d) log n), which is not ours at any eta.
//
// Result: the tree's start-goal path when the goal is reached (its cost is
// the tree's cost-to-come of the goal, a sum of true distances); vertices =
// the batch's vertices; edges = the tree's edges (= the valid LP calls);
// radius (R-NN) or k (K-NN) as used. Not solved when start or goal is
// invalid, the open set empties first, or the time limit passes (sampling
// is cut as in sPRM*; the expansion stops at the next vertex it would
// process). Deterministic for a seed and an exact index backend.

#include <utility>
#include <vector>

#include "nncd/core/registry.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/planner/batch_roadmap.hpp"
#include "nncd/planner/fmt_expansion.hpp"

namespace nncd {

template <Space S, class Cd, class Lp, class GraphTimer>
PlannerResult fmt_star(const S& space, const std::vector<double>& start, const std::vector<double>& goal,
                       NearestNeighbors& nn, StateStore& store, Cd& cd, Lp& lp, const PlannerOptions& options,
                       GraphTimer&& /*time_graph: not called, see above*/) {
  const Deadline deadline(options.time_limit_s);
  PlannerResult result;
  const std::optional<BatchRoadmap> roadmap =
      start_batch_roadmap(space, start, goal, nn, store, cd, options, deadline, result);
  if (!roadmap) return result;
  const BatchVertices& vertices = roadmap->vertices;
  const ConnectionRule& rule = roadmap->rule;
  // true: FMT* asks on demand, the "nn_on_demand" its descriptor below declares.
  FmtNeighborhoods near(nn, vertices, rule, resolved_neighbors(options.neighborhoods, true));
  const auto connect = [&](VertexId y, VertexId x) {
    return lp.valid_motion(store[vertices.base + y], store[vertices.base + x], MotionLabel::kPlain);
  };
  const FmtTree tree = fmt_expand(vertices.count, near, connect, FmtGuide{}, deadline);
  result.edges = tree.added;
  write_path(fmt_tree_path(tree), store, vertices, result);
  return result;
}

/// fmt_star in the planner registry (planner/registry.hpp).
struct FmtStarPlanner {
  static constexpr const char* name = "fmt_star";
  static ComponentInfo info() {
    return {name, "FMT*: a batch of samples and a lazy expansion from the start", {"batch", "nn_on_demand"}, {}};
  }
  template <class... Args>
  static PlannerResult run(Args&&... args) {
    return fmt_star(std::forward<Args>(args)...);
  }
};

}  // namespace nncd
