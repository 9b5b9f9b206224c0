#pragma once
// Lazy-sPRM* (the paper's batch variant of Hauser's Lazy-PRM*, Sec. 4.3):
// the roadmap of sPRM* built with CD on samples and NN only, then searched
// lazily: find the shortest start-goal path over the edges not yet known
// invalid, check its unchecked edges with LP from the start onwards, and
// at the first invalid one remove it and search again, until a path whose
// every edge is valid (solved) or none (not solved).
//
//   lazy_sprm_star(space, start, goal, nn, store, cd, lp, options, time_graph)
//
// Arguments as sprm_star() (sprm_star.hpp); what differs:
//  * The search is LPA* (lpa_star.hpp) with the distance to the goal as
//    heuristic, so a removal repairs only the cost-to-come values that
//    depended on the edge; the first search, every path read-back and every
//    removal + repair run inside time_graph.
//  * LP is called only on edges of a path the search returned, each edge at
//    most once (a valid answer is cached; an invalid edge is removed), as
//    (state u, state v), u < v: the same call sPRM* makes on that edge, so
//    with the same seed both see the same LP answers. The path found is then
//    a shortest path of sPRM*'s roadmap (every edge of it is valid, and it is
//    shortest among a superset of sPRM*'s edges), at a fraction of the LP
//    calls.
//  * result.edges: edges left in the roadmap (valid or unchecked).
//  * The time limit bounds the whole run: sampling, connecting, and the
//    lazy loop (polled once per path checked); a run stopped in the loop
//    returns not solved, as no path of it was fully checked.

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "nncd/core/registry.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/planner/batch_roadmap.hpp"
#include "nncd/planner/lpa_star.hpp"

namespace nncd {

template <Space S, class Cd, class Lp, class GraphTimer>
PlannerResult lazy_sprm_star(const S& space, const std::vector<double>& start, const std::vector<double>& goal,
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
  for_each_candidate_edge(nn, store, vertices, rule, options.neighborhoods, deadline,
                          [&](VertexId u, VertexId v, double cost) { graph.add_edge(u, v, cost); });

  std::vector<std::uint8_t> known_valid(graph.edges_added(), 0);
  std::optional<LpaStar> search;
  RoadmapPath path;
  time_graph([&] {
    search.emplace(graph, kStartVertex, kGoalVertex, distance_to_goal(space, store, vertices));
    if (search->compute()) path = search->path();
  });
  while (path.found()) {
    if (deadline.passed()) {
      path = RoadmapPath{};
      break;
    }
    std::optional<EdgeId> invalid;
    for (const EdgeId e : path.edges) {
      if (known_valid[e]) continue;
      const RoadmapEdge& edge = graph.edge(e);
      if (!lp.valid_motion(store[vertices.base + edge.u], store[vertices.base + edge.v], MotionLabel::kPlain)) {
        invalid = e;
        break;
      }
      known_valid[e] = 1;
    }
    if (!invalid) break;  // every edge of the path is valid
    time_graph([&] {
      graph.remove_edge(*invalid);
      search->edge_removed(*invalid);
      path = search->compute() ? search->path() : RoadmapPath{};
    });
  }
  result.edges = graph.edge_count();
  write_path(path, store, vertices, result);
  return result;
}

/// lazy_sprm_star in the planner registry (planner/registry.hpp).
struct LazySprmStarPlanner {
  static constexpr const char* name = "lazy_sprm_star";
  static ComponentInfo info() {
    return {name, "Lazy-sPRM*: the sPRM* roadmap with LP only on the edges of candidate paths", {"batch"}, {}};
  }
  template <class... Args>
  static PlannerResult run(Args&&... args) {
    return lazy_sprm_star(std::forward<Args>(args)...);
  }
};

}  // namespace nncd
