#pragma once
// LBT-RRT's lower-bound graph G_lb: a directed graph over the tree's
// vertices whose edges are not (all) collision-checked, with single-source
// shortest paths from vertex 0 kept up to date under edge insertion and
// deletion (Ramalingam and Reps 1996, the algorithm of OMPL's DynamicSSSP).
//
//  * add_edge(u, v, w): when it shortens the path to v, the vertices whose
//    distance falls are relaxed Dijkstra-fashion from v.
//  * remove_edge(u, v): removes every u -> v edge; when one of them was v's
//    shortest-path parent, v's shortest-path subtree (the affected
//    vertices) is cut off, each affected vertex takes the best in-edge from
//    an unaffected vertex, and Dijkstra over the affected settles the rest.
//  * Both report the vertices whose distance changed (`affected`), which is
//    what LBT-RRT re-examines.
//
// Unlike OMPL's, the queue is a binary heap of (distance, vertex) with stale
// entries skipped, so equal distances are not merged (OMPL's std::set keyed
// by distance drops ties) and ties are broken by vertex id.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "nncd/planner/tree.hpp"

namespace nncd {

class DynamicShortestPaths {
 public:
  struct Arc {
    TreeVertex to;
    double weight;
  };

  /// Vertex 0 is the source (distance 0); later ones start unreachable.
  TreeVertex add_vertex() {
    const auto v = static_cast<TreeVertex>(distance_.size());
    distance_.push_back(v == 0 ? 0.0 : kInf);
    parent_.push_back(kNoTreeVertex);
    parent_weight_.push_back(0.0);
    out_.emplace_back();
    in_.emplace_back();
    mark_.push_back(0);
    return v;
  }

  void add_edge(TreeVertex u, TreeVertex v, double weight, std::vector<TreeVertex>& affected) {
    affected.clear();
    out_[u].push_back({v, weight});
    in_[v].push_back({u, weight});
    ++edges_;
    if (!(distance_[u] + weight < distance_[v])) return;
    set_distance(v, u, weight, distance_[u] + weight);
    heap_ = {};
    heap_.push({distance_[v], v});
    settle(affected);
  }

  /// False when there was no u -> v edge.
  bool remove_edge(TreeVertex u, TreeVertex v, std::vector<TreeVertex>& affected) {
    affected.clear();
    const std::size_t removed = erase_arcs(out_[u], v) + erase_arcs(in_[v], u);
    edges_ -= removed / 2;
    if (removed == 0) return false;
    if (parent_[v] != u) return true;
    cut_subtree(v, affected);
    reconnect(affected);
    for (TreeVertex a : affected) mark_[a] = 0;
    return true;
  }

  double distance(TreeVertex v) const { return distance_[v]; }
  TreeVertex parent(TreeVertex v) const { return parent_[v]; }
  /// The weight of the edge parent(v) -> v.
  double parent_weight(TreeVertex v) const { return parent_weight_[v]; }
  std::size_t vertex_count() const { return distance_.size(); }
  std::size_t edge_count() const { return edges_; }
  const std::vector<Arc>& out_arcs(TreeVertex u) const { return out_[u]; }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  using Entry = std::pair<double, TreeVertex>;

  void set_distance(TreeVertex v, TreeVertex parent, double weight, double distance) {
    distance_[v] = distance;
    parent_[v] = parent;
    parent_weight_[v] = weight;
  }

  static std::size_t erase_arcs(std::vector<Arc>& arcs, TreeVertex to) {
    return static_cast<std::size_t>(std::erase_if(arcs, [&](const Arc& a) { return a.to == to; }));
  }

  // Dijkstra from the heap's entries; reports each settled vertex once.
  void settle(std::vector<TreeVertex>& affected) {
    while (!heap_.empty()) {
      const auto [d, u] = heap_.top();
      heap_.pop();
      if (d != distance_[u]) continue;  // stale
      if (!mark_[u]) {
        mark_[u] = 1;
        affected.push_back(u);
      }
      for (const Arc& arc : out_[u])
        if (d + arc.weight < distance_[arc.to]) {
          set_distance(arc.to, u, arc.weight, d + arc.weight);
          heap_.push({distance_[arc.to], arc.to});
        }
    }
    for (TreeVertex a : affected) mark_[a] = 0;
  }

  // Phase 1: v and its shortest-path descendants, marked, distances unset.
  void cut_subtree(TreeVertex v, std::vector<TreeVertex>& affected) {
    mark_[v] = 1;
    affected.push_back(v);
    for (std::size_t head = 0; head < affected.size(); ++head)
      for (const Arc& arc : out_[affected[head]])
        if (!mark_[arc.to] && parent_[arc.to] == affected[head]) {
          mark_[arc.to] = 1;
          affected.push_back(arc.to);
        }
    for (TreeVertex a : affected) set_distance(a, kNoTreeVertex, 0.0, kInf);
  }

  // Phase 2: the best in-edge from outside the cut, then Dijkstra inside it.
  // Every affected vertex stays reported (also one left unreachable).
  void reconnect(const std::vector<TreeVertex>& affected) {
    heap_ = {};
    for (TreeVertex a : affected) {
      for (const Arc& arc : in_[a])
        if (!mark_[arc.to] && distance_[arc.to] + arc.weight < distance_[a])
          set_distance(a, arc.to, arc.weight, distance_[arc.to] + arc.weight);
      if (distance_[a] < kInf) heap_.push({distance_[a], a});
    }
    while (!heap_.empty()) {
      const auto [d, u] = heap_.top();
      heap_.pop();
      if (d != distance_[u]) continue;
      for (const Arc& arc : out_[u])
        if (d + arc.weight < distance_[arc.to]) {
          set_distance(arc.to, u, arc.weight, d + arc.weight);
          heap_.push({distance_[arc.to], arc.to});
        }
    }
  }

  std::vector<double> distance_;
  std::vector<TreeVertex> parent_;
  std::vector<double> parent_weight_;
  std::vector<std::vector<Arc>> out_, in_;  // in_[v]: arcs u -> v stored as {u, weight}
  std::vector<std::uint8_t> mark_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap_;
  std::size_t edges_ = 0;
};

}  // namespace nncd
