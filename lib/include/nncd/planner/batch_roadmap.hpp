#pragma once
// What sPRM* and Lazy-sPRM* share: the batch roadmap's vertices and its
// candidate edges, built with CD on samples and NN only (no LP here).
//
//  * Vertices. The start and the goal are checked first (one CD call each);
//    if either is invalid there is nothing to plan. Then `samples` states
//    are drawn uniformly (space.sample, Rng seeded by options.seed) and each
//    is checked exactly once; the valid ones are added to the store. Vertex
//    v of the roadmap is store id base + v: the start is vertex 0, the goal
//    vertex 1, the valid samples follow in the order they were drawn. All
//    ids are then given to the index in one build().
//  * n. The radius and k use n = the number of roadmap vertices, start and
//    goal included (Karaman and Frazzoli's n: the free samples the roadmap
//    is built on), not the number drawn.
//  * Connection (connection.hpp): a ConnectionSchedule decided at this n.
//    R-NN: r_n of Eq. 1 (mu = options.free_measure or the space's measure);
//    with the heuristic, when Sec. 5.3 applies, the projected ball of
//    radius r_X1(n) in X1. K-NN: k = min(k_n(d, n), n - 1) nearest others.
//  * Candidate edges. R-NN with options.neighborhoods = all-pairs (or auto,
//    the default): one AP call, nn.all_pairs_within() at the rule's query
//    radius (filtered by the projection under the heuristic; batch_pairs()),
//    the paper's "one AP call" of a batch planner. Otherwise (K-NN, or
//    per-vertex) each vertex is queried once, in vertex order. Either way
//    an edge {u, v} is reported once, oriented u < v, in the same order: by
//    u, then as u's query sorts its neighbours (distance, then id), so both
//    ways give the same roadmap on an exact index. Its cost is the distance
//    the index reports (the true distance). K-NN edges are the symmetric
//    closure (v in knn(u) or u in knn(v)).
//  * Time limit: sampling stops when it passes (checked every 64 samples),
//    and so does connecting (checked per vertex); what was built is kept.
//    Indexing the samples (one build()) and the AP call are not
//    interrupted.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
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
#include "nncd/planner/roadmap.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

inline constexpr VertexId kStartVertex = 0;
inline constexpr VertexId kGoalVertex = 1;

/// The vertices of a batch roadmap in a StateStore.
struct BatchVertices {
  bool endpoints_valid = false;  // start and goal passed CD
  Id base = 0;                   // store id of vertex 0 (the start)
  std::size_t count = 0;         // vertices, start and goal included
};

/// Checks start and goal, then samples and checks options.samples states.
template <Space S, class Cd>
BatchVertices sample_batch_vertices(const S& space, const std::vector<double>& start, const std::vector<double>& goal,
                                    StateStore& store, Cd& cd, const PlannerOptions& options,
                                    const Deadline& deadline) {
  const auto size = static_cast<std::size_t>(space.state_size());
  if (start.size() != size || goal.size() != size)
    throw InputError("planner: start and goal need " + std::to_string(size) + " values each");
  if (store.state_size() != space.state_size())
    throw InputError("planner: the state store's state size does not match the space");

  BatchVertices out;
  out.base = static_cast<Id>(store.size());
  if (!cd.valid(start.data()) || !cd.valid(goal.data())) return out;
  out.endpoints_valid = true;
  store.reserve(store.size() + 2 + options.samples);
  store.add(start.data());
  store.add(goal.data());
  Rng rng(options.seed);
  std::vector<double> sample(size);
  for (std::size_t i = 0; i < options.samples; ++i) {
    if (i % 64 == 0 && deadline.passed()) break;
    space.sample(rng, sample.data());
    if (cd.valid(static_cast<const double*>(sample.data()))) store.add(sample.data());
  }
  out.count = store.size() - out.base;
  return out;
}

/// The rule at the roadmap's n vertices (connection.hpp), k capped by the
/// n - 1 other vertices there are.
inline ConnectionRule batch_rule(const ConnectionSchedule& schedule, std::size_t n) {
  ConnectionRule rule = schedule.at(n);
  if (rule.connection == Connection::kKNearest) rule.k = std::min(rule.k, n > 0 ? n - 1 : 0);
  return rule;
}

/// Gives every vertex to the (empty) index in one build(), after telling it
/// the radius it will be asked (R-NN; K-NN asks none).
inline void index_batch_vertices(NearestNeighbors& nn, const BatchVertices& vertices, const ConnectionRule& rule) {
  if (rule.connection != Connection::kKNearest) nn.expect_radius(rule.query_radius);
  std::vector<Id> ids(vertices.count);
  for (std::size_t v = 0; v < ids.size(); ++v) ids[v] = vertices.base + static_cast<Id>(v);
  nn.build(ids);
}

/// What sPRM*, Lazy-sPRM* and FMT* start from: the checked vertices, the
/// rule at their n (with the schedule its projection lives in), indexed.
struct BatchRoadmap {
  BatchVertices vertices;
  ConnectionSchedule schedule;
  ConnectionRule rule;
};

/// Samples and checks the vertices, decides the rule at their n and gives
/// them to `nn`; fills result.vertices, radius and k. Nothing when start or
/// goal is invalid (result untouched: not solved).
template <Space S, class Cd>
std::optional<BatchRoadmap> start_batch_roadmap(const S& space, const std::vector<double>& start,
                                                const std::vector<double>& goal, NearestNeighbors& nn,
                                                StateStore& store, Cd& cd, const PlannerOptions& options,
                                                const Deadline& deadline, PlannerResult& result) {
  const BatchVertices vertices = sample_batch_vertices(space, start, goal, store, cd, options, deadline);
  if (!vertices.endpoints_valid) return std::nullopt;
  BatchRoadmap roadmap{vertices, ConnectionSchedule(space, options, vertices.count), {}};
  roadmap.rule = batch_rule(roadmap.schedule, vertices.count);
  result.vertices = vertices.count;
  result.radius = roadmap.rule.radius;
  result.k = roadmap.rule.k;
  index_batch_vertices(nn, vertices, roadmap.rule);
  return roadmap;
}

/// A candidate edge {u, v}, u < v, and its cost (the true distance).
struct BatchPair {
  VertexId u, v;
  double cost;
};

/// Whether a batch's neighbourhoods under `connection` come from one AP call
/// (kAuto: yes, for a planner that needs every neighbourhood; one that asks
/// on demand resolves `how` first, resolved_neighbors()).
inline bool uses_all_pairs(Connection connection, BatchNeighbors how) {
  return how != BatchNeighbors::kPerVertex && connection != Connection::kKNearest;
}

/// Every R-NN pair of the batch's vertices under `rule` (not K-NN) from one
/// nn.all_pairs_within() call (`nn` holds exactly the batch's ids), in the
/// order per-vertex queries report them: by u, then distance, then v.
inline std::vector<BatchPair> batch_pairs(const NearestNeighbors& nn, const BatchVertices& vertices,
                                          const ConnectionRule& rule) {
  std::vector<NeighborPair> found;
  nn.all_pairs_within(rule.query_radius, found);
  std::vector<BatchPair> out;
  out.reserve(found.size());
  for (const NeighborPair& p : found) {
    if (rule.projection != nullptr && rule.projection->distance(nn.store()[p.i], nn.store()[p.j]) > rule.radius)
      continue;
    out.push_back({static_cast<VertexId>(p.i - vertices.base), static_cast<VertexId>(p.j - vertices.base), p.distance});
  }
  std::vector<NeighborPair>().swap(found);  // before the sort: one copy of the pairs at a time
  std::sort(out.begin(), out.end(), [](const BatchPair& a, const BatchPair& b) {
    return a.u != b.u ? a.u < b.u : a.cost != b.cost ? a.cost < b.cost : a.v < b.v;
  });
  return out;
}

/// Calls edge(u, v, cost), u < v, once for every candidate edge.
template <class EdgeFn>
void for_each_candidate_edge(const NearestNeighbors& nn, const StateStore& store, const BatchVertices& vertices,
                             const ConnectionRule& rule, BatchNeighbors how, const Deadline& deadline, EdgeFn&& edge) {
  if (uses_all_pairs(rule.connection, how)) {
    if (deadline.passed()) return;
    const std::vector<BatchPair> pairs = batch_pairs(nn, vertices, rule);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      if (i > 0 && pairs[i].u != pairs[i - 1].u && deadline.passed()) return;  // per vertex, as below
      edge(pairs[i].u, pairs[i].v, pairs[i].cost);
    }
    return;
  }
  const std::size_t n = vertices.count;
  // earlier[v]: the vertices u < v whose query already reported {u, v}, in
  // increasing order (queries run in vertex order), for the dedupe.
  std::vector<std::vector<VertexId>> earlier(n);
  std::vector<Neighbor> near;
  for (std::size_t i = 0; i < n; ++i) {
    if (deadline.passed()) break;
    const auto u = static_cast<VertexId>(i);
    const double* q = store[vertices.base + u];
    connection_neighbors(nn, q, rule, near, 1);  // + 1: the vertex itself (K-NN)
    const std::size_t limit = rule.connection == Connection::kKNearest ? rule.k : near.max_size();
    std::size_t taken = 0;
    for (const Neighbor& nb : near) {
      const auto v = static_cast<VertexId>(nb.id - vertices.base);
      if (v == u) continue;
      if (taken++ == limit) break;
      if (v > u) {
        earlier[v].push_back(u);
        edge(u, v, nb.distance);
      } else if (!std::binary_search(earlier[u].begin(), earlier[u].end(), v)) {
        edge(v, u, nb.distance);
      }
    }
    std::vector<VertexId>().swap(earlier[u]);  // not needed past u's query
  }
}

/// Copies the path's states and cost into `result`.
inline void write_path(const RoadmapPath& path, const StateStore& store, const BatchVertices& vertices,
                       PlannerResult& result) {
  if (!path.found()) return;
  result.solved = true;
  result.cost = path.cost;
  result.path.clear();
  const auto size = static_cast<std::size_t>(store.state_size());
  for (VertexId v : path.vertices) {
    const double* s = store[vertices.base + v];
    result.path.emplace_back(s, s + size);
  }
}

/// h(v) = distance(v, goal) for A* and LPA* (consistent: costs are distances).
template <Space S>
std::vector<double> distance_to_goal(const S& space, const StateStore& store, const BatchVertices& vertices) {
  std::vector<double> h(vertices.count);
  const double* goal = store[vertices.base + kGoalVertex];
  for (std::size_t v = 0; v < h.size(); ++v) h[v] = space.distance(store[vertices.base + static_cast<Id>(v)], goal);
  return h;
}

}  // namespace nncd
