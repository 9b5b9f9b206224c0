#pragma once
// Lifelong Planning A* (Koenig, Likhachev and Furcy, "Lifelong Planning A*",
// AIJ 2004): a shortest path from start to goal on a Roadmap, kept up to
// date as edges are removed, by repairing only the vertices whose
// cost-to-come changes instead of searching again from scratch.
//
// Each vertex has g (its cost-to-come as last expanded) and rhs (the
// one-step look-ahead min over live neighbours s' of g(s') + c(s', s),
// 0 at the start); a vertex is consistent when g == rhs, and the queue holds
// exactly the inconsistent ones, keyed [min(g, rhs) + h; min(g, rhs)] with
// ties broken by vertex id (so results are deterministic). This is the
// paper's optimised version (Fig. 6): an expansion lowers a successor's rhs
// by one comparison, and an edge removal recomputes rhs only at an end
// whose rhs the edge was supporting. The search stops once the goal is
// consistent and no queued key is below its key; g(goal) is then the
// shortest-path cost and the path is read back by following, from the goal,
// the neighbour minimising g(s') + c(s', s).
//
// Use: compute(); read path(); remove edges from the roadmap, calling
// edge_removed(e) after each; compute() again. The heuristic h must be
// consistent (|h(u) - h(v)| <= c(u, v)), e.g. the distance to the goal.

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "nncd/planner/roadmap.hpp"

namespace nncd {

class LpaStar {
 public:
  /// `graph` must outlive this and may only lose edges (through
  /// edge_removed()); `heuristic` has one value per vertex (empty: 0).
  LpaStar(const Roadmap& graph, VertexId start, VertexId goal, std::vector<double> heuristic = {})
      : graph_(graph),
        start_(start),
        goal_(goal),
        h_(std::move(heuristic)),
        g_(graph.vertex_count(), kInf),
        rhs_(graph.vertex_count(), kInf),
        heap_pos_(graph.vertex_count(), kAbsent) {
    const std::size_t n = graph.vertex_count();
    if (start >= n || goal >= n) throw std::invalid_argument("LpaStar: bad start or goal");
    if (h_.empty()) h_.assign(n, 0.0);
    if (h_.size() != n) throw std::invalid_argument("LpaStar: one heuristic value per vertex");
    rhs_[start_] = 0.0;
    update_vertex(start_);
  }

  /// Brings the search up to date; true when the goal is reachable.
  bool compute() {
    while (!heap_.empty() && (less(heap_.front(), key_of(goal_)) || rhs_[goal_] != g_[goal_])) {
      const VertexId u = heap_.front().vertex;
      ++expansions_;
      if (g_[u] > rhs_[u]) {
        // Over-consistent: settle u and offer the lower g to its neighbours.
        g_[u] = rhs_[u];
        heap_remove(u);
        for (const RoadmapArc& arc : graph_.arcs(u)) {
          if (!graph_.alive(arc.edge) || arc.to == start_) continue;
          const double through = g_[u] + graph_.edge(arc.edge).cost;
          if (through < rhs_[arc.to]) {
            rhs_[arc.to] = through;
            update_vertex(arc.to);
          }
        }
      } else {
        // Under-consistent: u lost its support; reopen it and every
        // neighbour whose rhs came through it.
        const double g_old = g_[u];
        g_[u] = kInf;
        if (u != start_) rhs_[u] = best_predecessor_cost(u);
        update_vertex(u);
        for (const RoadmapArc& arc : graph_.arcs(u)) {
          if (!graph_.alive(arc.edge) || arc.to == start_) continue;
          if (rhs_[arc.to] == g_old + graph_.edge(arc.edge).cost) {
            rhs_[arc.to] = best_predecessor_cost(arc.to);
            update_vertex(arc.to);
          }
        }
      }
    }
    return g_[goal_] < kInf;
  }

  /// After graph.remove_edge(e): the cost of e went to infinity.
  void edge_removed(EdgeId e) {
    const RoadmapEdge& edge = graph_.edge(e);
    if (graph_.alive(e)) throw std::logic_error("LpaStar::edge_removed: the edge is still in the roadmap");
    repair_end(edge.u, edge.v, edge.cost);
    repair_end(edge.v, edge.u, edge.cost);
  }

  /// The current shortest path (call after compute()); empty if none.
  RoadmapPath path() const {
    RoadmapPath out;
    if (!(g_[goal_] < kInf)) return out;
    out.cost = g_[goal_];
    VertexId v = goal_;
    out.vertices.push_back(v);
    while (v != start_) {
      double best = kInf;
      VertexId best_vertex = v;
      EdgeId best_edge = 0;
      for (const RoadmapArc& arc : graph_.arcs(v)) {
        if (!graph_.alive(arc.edge)) continue;
        const double through = g_[arc.to] + graph_.edge(arc.edge).cost;
        if (through < best || (through == best && arc.to < best_vertex)) {
          best = through;
          best_vertex = arc.to;
          best_edge = arc.edge;
        }
      }
      if (best_vertex == v || out.vertices.size() > graph_.vertex_count())
        throw std::logic_error("LpaStar::path: no consistent predecessor chain (compute() not called?)");
      v = best_vertex;
      out.vertices.push_back(v);
      out.edges.push_back(best_edge);
    }
    std::reverse(out.vertices.begin(), out.vertices.end());
    std::reverse(out.edges.begin(), out.edges.end());
    return out;
  }

  double cost() const { return g_[goal_]; }
  double g(VertexId v) const { return g_[v]; }
  double rhs(VertexId v) const { return rhs_[v]; }
  /// Vertices expanded by every compute() so far.
  std::size_t expansions() const { return expansions_; }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);

  struct Entry {
    double k1, k2;
    VertexId vertex;
  };

  static bool less(const Entry& a, const Entry& b) {
    if (a.k1 != b.k1) return a.k1 < b.k1;
    if (a.k2 != b.k2) return a.k2 < b.k2;
    return a.vertex < b.vertex;
  }

  Entry key_of(VertexId v) const {
    const double m = std::min(g_[v], rhs_[v]);
    return {m + h_[v], m, v};
  }

  double best_predecessor_cost(VertexId v) const {
    double best = kInf;
    for (const RoadmapArc& arc : graph_.arcs(v))
      if (graph_.alive(arc.edge)) best = std::min(best, g_[arc.to] + graph_.edge(arc.edge).cost);
    return best;
  }

  // The edge from `from` to `to`, of cost `cost`, is gone: if it supported
  // rhs(to), recompute it.
  void repair_end(VertexId from, VertexId to, double cost) {
    if (to == start_ || rhs_[to] != g_[from] + cost) return;
    rhs_[to] = best_predecessor_cost(to);
    update_vertex(to);
  }

  void update_vertex(VertexId v) {
    const bool queued = heap_pos_[v] != kAbsent;
    if (g_[v] != rhs_[v]) {
      if (queued) {
        heap_update(v);
      } else {
        heap_pos_[v] = heap_.size();
        heap_.push_back(key_of(v));
        sift_up(heap_.size() - 1);
      }
    } else if (queued) {
      heap_remove(v);
    }
  }

  // An indexed binary heap: heap_pos_[v] is v's slot, so that keys can be
  // changed and vertices removed in O(log n).
  void heap_update(VertexId v) {
    const std::size_t i = heap_pos_[v];
    heap_[i] = key_of(v);
    sift_up(i);
    sift_down(heap_pos_[v]);
  }

  void heap_remove(VertexId v) {
    const std::size_t i = heap_pos_[v];
    heap_pos_[v] = kAbsent;
    if (i + 1 == heap_.size()) {
      heap_.pop_back();
      return;
    }
    heap_[i] = heap_.back();
    heap_.pop_back();
    const VertexId moved = heap_[i].vertex;
    heap_pos_[moved] = i;
    sift_up(i);
    sift_down(heap_pos_[moved]);
  }

  void place(std::size_t i, const Entry& e) {
    heap_[i] = e;
    heap_pos_[e.vertex] = i;
  }

  void sift_up(std::size_t i) {
    const Entry e = heap_[i];
    while (i > 0) {
      const std::size_t parent = (i - 1) / 2;
      if (!less(e, heap_[parent])) break;
      place(i, heap_[parent]);
      i = parent;
    }
    place(i, e);
  }

  void sift_down(std::size_t i) {
    const Entry e = heap_[i];
    const std::size_t n = heap_.size();
    for (;;) {
      std::size_t child = 2 * i + 1;
      if (child >= n) break;
      if (child + 1 < n && less(heap_[child + 1], heap_[child])) ++child;
      if (!less(heap_[child], e)) break;
      place(i, heap_[child]);
      i = child;
    }
    place(i, e);
  }

  const Roadmap& graph_;
  VertexId start_, goal_;
  std::vector<double> h_;
  std::vector<double> g_, rhs_;
  std::vector<Entry> heap_;
  std::vector<std::size_t> heap_pos_;
  std::size_t expansions_ = 0;
};

}  // namespace nncd
