#pragma once
// An undirected roadmap over vertices 0 .. n - 1 with weighted edges that can
// be removed (Lazy-sPRM* deletes the edges LP rejects), and A* / Dijkstra on
// it. Edge ids are dense in order of addition and stay valid after removal.
//
// shortest_path() is A* with an admissible, consistent heuristic given per
// vertex (the distance to the goal is one, since edge costs are distances);
// an empty heuristic makes it Dijkstra. Ties are broken by vertex id, so the
// same roadmap always gives the same path.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

namespace nncd {

using VertexId = std::uint32_t;
using EdgeId = std::uint32_t;

struct RoadmapEdge {
  VertexId u, v;
  double cost;
};

/// One end of an edge seen from the other.
struct RoadmapArc {
  VertexId to;
  EdgeId edge;
};

class Roadmap {
 public:
  explicit Roadmap(std::size_t vertices = 0) : arcs_(vertices) {}

  std::size_t vertex_count() const { return arcs_.size(); }
  /// Edges added and not removed.
  std::size_t edge_count() const { return alive_count_; }
  /// Every edge ever added (ids are 0 .. this - 1).
  std::size_t edges_added() const { return edges_.size(); }

  EdgeId add_edge(VertexId u, VertexId v, double cost) {
    if (u >= vertex_count() || v >= vertex_count() || u == v)
      throw std::invalid_argument("Roadmap::add_edge: bad vertex ids");
    const auto e = static_cast<EdgeId>(edges_.size());
    edges_.push_back({u, v, cost});
    alive_.push_back(1);
    ++alive_count_;
    arcs_[u].push_back({v, e});
    arcs_[v].push_back({u, e});
    return e;
  }

  /// Marks the edge removed; adjacency skips it from then on.
  void remove_edge(EdgeId e) {
    if (alive_.at(e)) {
      alive_[e] = 0;
      --alive_count_;
    }
  }

  bool alive(EdgeId e) const { return alive_[e] != 0; }
  const RoadmapEdge& edge(EdgeId e) const { return edges_[e]; }

  /// Arcs out of u, removed ones included: callers test alive(arc.edge).
  std::span<const RoadmapArc> arcs(VertexId u) const { return arcs_[u]; }

 private:
  std::vector<std::vector<RoadmapArc>> arcs_;
  std::vector<RoadmapEdge> edges_;
  std::vector<std::uint8_t> alive_;
  std::size_t alive_count_ = 0;
};

/// A path through the roadmap: vertices from start to goal, the edges
/// between them, and the sum of their costs. Empty when there is none.
struct RoadmapPath {
  std::vector<VertexId> vertices;
  std::vector<EdgeId> edges;
  double cost = std::numeric_limits<double>::infinity();
  bool found() const { return !vertices.empty(); }
};

/// A* from start to goal over the live edges; heuristic[v] must not exceed
/// the cost from v to the goal and must be consistent (empty: Dijkstra).
inline RoadmapPath shortest_path(const Roadmap& graph, VertexId start, VertexId goal,
                                 std::span<const double> heuristic = {}) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const std::size_t n = graph.vertex_count();
  if (start >= n || goal >= n) throw std::invalid_argument("shortest_path: bad start or goal");
  if (!heuristic.empty() && heuristic.size() != n)
    throw std::invalid_argument("shortest_path: one heuristic value per vertex");
  const auto h = [&](VertexId v) { return heuristic.empty() ? 0.0 : heuristic[v]; };

  std::vector<double> g(n, kInf);
  std::vector<VertexId> parent(n);
  std::vector<EdgeId> parent_edge(n);
  std::vector<std::uint8_t> closed(n, 0);
  // (f, vertex), smallest first; stale entries are skipped when popped.
  using Entry = std::pair<double, VertexId>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  g[start] = 0.0;
  open.push({h(start), start});
  while (!open.empty()) {
    const VertexId u = open.top().second;
    open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    if (u == goal) break;
    for (const RoadmapArc& arc : graph.arcs(u)) {
      if (!graph.alive(arc.edge) || closed[arc.to]) continue;
      const double candidate = g[u] + graph.edge(arc.edge).cost;
      if (candidate < g[arc.to]) {
        g[arc.to] = candidate;
        parent[arc.to] = u;
        parent_edge[arc.to] = arc.edge;
        open.push({candidate + h(arc.to), arc.to});
      }
    }
  }

  RoadmapPath path;
  if (!closed[goal]) return path;
  path.cost = g[goal];
  for (VertexId v = goal; v != start; v = parent[v]) {
    path.vertices.push_back(v);
    path.edges.push_back(parent_edge[v]);
  }
  path.vertices.push_back(start);
  std::reverse(path.vertices.begin(), path.vertices.end());
  std::reverse(path.edges.begin(), path.edges.end());
  return path;
}

}  // namespace nncd
