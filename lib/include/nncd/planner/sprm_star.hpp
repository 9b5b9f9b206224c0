#pragma once
// sPRM* (Karaman and Frazzoli 2011; the paper's sPRM*): a batch roadmap of
// uniform samples where LP is called on every candidate edge, then one
// shortest-path search from start to goal.
//
//   sprm_star(space, start, goal, nn, store, cd, lp, options, time_graph)
//
//  * space: the typed C-space; start, goal: states of it.
//  * nn: an empty index over `store`; the planner adds the roadmap's
//    states to `store` and builds `nn` over their ids, then finds the
//    candidate edges with one AP call (R-NN) or one query per vertex (K-NN,
//    or options.neighborhoods = per-vertex; batch_roadmap.hpp).
//  * cd.valid(const double*) is CD: called once on start and goal, then
//    exactly once per sample (options.samples of them).
//  * lp.valid_motion(a, b, MotionLabel) is LP: called exactly once per
//    distinct candidate edge {u, v}, as (state u, state v) with u < v
//    (a DiscreteMotionValidator, or the profiler's timed one).
//  * time_graph(f) runs f(), the graph search (A* with the distance to the
//    goal as heuristic), so that a profiler can time it; pass
//    [](auto&& f) { f(); } when nothing is timed.
//
// Result: the shortest path in the roadmap of LP-valid edges; vertices and
// edges are those of that roadmap; radius (R-NN) or k (K-NN) as used.
// Not solved when start or goal is invalid or no path exists. The same
// seed and index backend give the same result (exact backends agree).

#include <utility>
#include <vector>

#include "nncd/core/registry.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/planner/batch_roadmap.hpp"

namespace nncd {

template <Space S, class Cd, class Lp, class GraphTimer>
PlannerResult sprm_star(const S& space, const std::vector<double>& start, const std::vector<double>& goal,
                        NearestNeighbors& nn, StateStore& store, Cd& cd, Lp& lp, const PlannerOptions& options,
                        GraphTimer&& time_graph) {
  const Deadline deadline(options.time_limit_s);
  PlannerResult result;
  const std::optional<BatchRoadmap> roadmap =
      start_batch_roadmap(space, start, goal, nn, store, cd, options, deadline, result);
  if (!roadmap) return result;
  const BatchVertices& vertices = roadmap->vertices;
  const ConnectionRule& rule = roadmap->rule;
  Roadmap graph(vertices.count);
  for_each_candidate_edge(
      nn, store, vertices, rule, options.neighborhoods, deadline, [&](VertexId u, VertexId v, double cost) {
        if (lp.valid_motion(store[vertices.base + u], store[vertices.base + v], MotionLabel::kPlain))
          graph.add_edge(u, v, cost);
      });
  result.edges = graph.edge_count();

  RoadmapPath path;
  time_graph([&] {
    const std::vector<double> h = distance_to_goal(space, store, vertices);
    path = shortest_path(graph, kStartVertex, kGoalVertex, h);
  });
  write_path(path, store, vertices, result);
  return result;
}

/// sprm_star in the planner registry (planner/registry.hpp).
struct SprmStarPlanner {
  static constexpr const char* name = "sprm_star";
  static ComponentInfo info() {
    return {name, "sPRM*: a batch roadmap, LP on every candidate edge, then one search", {"batch"}, {}};
  }
  template <class... Args>
  static PlannerResult run(Args&&... args) {
    return sprm_star(std::forward<Args>(args)...);
  }
};

}  // namespace nncd
