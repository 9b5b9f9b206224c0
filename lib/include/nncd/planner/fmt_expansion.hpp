#pragma once
// The lazy dynamic-programming expansion of FMT* (Janson, Schmerling, Clark
// and Pavone, "Fast marching tree", IJRR 2015, Alg. 2), shared by fmt_star()
// and mplb(): FMT* runs it with no guide, MPLB with lower bounds on the
// cost-to-go and the best cost found so far.
//
// Vertices are a batch's (batch_roadmap.hpp: start 0, goal 1, samples
// after); each is unvisited, open or closed. The start is open at cost 0.
// Repeatedly z = the open vertex of smallest key (cost-to-come, plus h(z)
// under a guide; ties by vertex id):
//  * z == goal: solved (Janson's "z in X_goal", OMPL's loop condition); the
//    goal's cost was final when it was added (FMT* never rewires).
//  * for each unvisited neighbour x of z (in N(z)'s order): y = argmin over
//    the OPEN neighbours of x of cost(y) + c(y, x) (first in N(x)'s order on
//    ties), then ONE LP call on (y, x): valid -> x joins the tree under y,
//    invalid -> x stays unvisited ("lazy": no other parent is tried now; a
//    later z may offer a new argmin). Vertices added while z is processed
//    only become open after it, so they are not parents of z's other
//    neighbours (Janson's V_open,new; OMPL's H_new).
//  * z is closed; the new vertices are opened.
//  * the open set is empty: not solved.
// As in OMPL's FMT (cacheCC, on by default) an (y, x) pair found invalid is
// remembered and not asked again: the run is Janson's FMT*, with fewer LP
// calls. Hence the LP bounds: calls <= offers (pairs (z, x), x an unvisited
// neighbour of an expanded z), since each offer makes at most one call; at
// most one valid call per vertex (the one that adds it: FmtTree::added of
// them); every pair asked at most once, y in the tree and x not, and y a
// neighbour of x.
//
// A guide (MPLB) changes two things: the key is cost + h (A*-like order)
// and an x is left unvisited, without an LP call, when h(x) is infinite or
// cost(y) + c(y, x) + h(x) >= bound (it cannot lie on a path cheaper than
// bound when h is a lower bound on the cost-to-go). No guide: plain FMT*.
//
// Neighbourhoods come from a class with `std::span<const FmtArc> of(v)`:
// FmtNeighborhoods queries the index on first need and caches (FMT* and
// OMPL's saveNeighborhood), so each vertex's neighbourhood is queried at
// most once, or, for R-NN with all pairs (MPLB's default; FMT*'s with
// --neighborhoods all-pairs), makes one AP call for all of them at the
// first need; MPLB passes them all queried up front (R-NN) or their
// symmetric closure (K-NN, mplb.hpp). The spans must stay valid while other
// vertices' neighbourhoods are computed.
//
// No graph timing happens here: heap operations are not wrapped one by one
// (that would cost more than they do); callers say what they time.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <queue>
#include <span>
#include <utility>
#include <vector>

#include "nncd/nn/index.hpp"
#include "nncd/nn/state_store.hpp"
#include "nncd/planner/batch_roadmap.hpp"
#include "nncd/planner/connection.hpp"
#include "nncd/planner/deadline.hpp"
#include "nncd/planner/roadmap.hpp"

namespace nncd {

/// A neighbour of a batch vertex and the (true) distance to it.
struct FmtArc {
  VertexId to;
  double cost;
};

/// Each vertex's neighbourhood under `rule`, queried on first need and
/// cached. R-NN: every other vertex within the rule (symmetric); with
/// BatchNeighbors::kAllPairs or kAuto (a caller that asks on demand, FMT*,
/// resolves auto first) the first need makes one AP call for every vertex
/// (batch_pairs()), with kPerVertex one R-NN query per vertex asked for.
/// K-NN: the vertex's own rule.k nearest others, as OMPL's FMT with
/// nearestK, so the relation is directed: z offers x when x is among z's k
/// nearest, and x picks its parent among its own k nearest. Either R-NN way
/// gives each list in the order of the vertex's own query (distance, then
/// id).
class FmtNeighborhoods {
 public:
  /// `nn` holds exactly the ids of `vertices` and outlives this.
  FmtNeighborhoods(const NearestNeighbors& nn, const BatchVertices& vertices, const ConnectionRule& rule,
                   BatchNeighbors how)
      : nn_(nn),
        vertices_(vertices),
        rule_(rule),
        all_pairs_(uses_all_pairs(rule.connection, how)),
        arcs_(vertices.count),
        known_(vertices.count, 0) {}

  std::span<const FmtArc> of(VertexId v) {
    if (!known_[v]) all_pairs_ ? compute_all() : compute(v);
    return arcs_[v];
  }

  /// NN calls made: one per vertex whose neighbourhood was asked for, or
  /// the one AP call.
  std::size_t queries() const { return queries_; }

 private:
  void compute_all() {
    ++queries_;
    std::vector<std::size_t> degree(arcs_.size(), 0);
    std::vector<BatchPair> pairs = batch_pairs(nn_, vertices_, rule_);
    for (const BatchPair& p : pairs) ++degree[p.u], ++degree[p.v];
    for (std::size_t v = 0; v < arcs_.size(); ++v) arcs_[v].reserve(degree[v]);
    for (const BatchPair& p : pairs) {
      arcs_[p.u].push_back({p.v, p.cost});
      arcs_[p.v].push_back({p.u, p.cost});
    }
    std::vector<BatchPair>().swap(pairs);  // the arcs hold them now
    for (std::vector<FmtArc>& list : arcs_)
      std::sort(list.begin(), list.end(),
                [](const FmtArc& a, const FmtArc& b) { return a.cost != b.cost ? a.cost < b.cost : a.to < b.to; });
    std::fill(known_.begin(), known_.end(), 1);
  }

  void compute(VertexId v) {
    known_[v] = 1;
    ++queries_;
    connection_neighbors(nn_, nn_.store()[vertices_.base + v], rule_, scratch_, 1);  // + 1: v itself (K-NN)
    const std::size_t limit = rule_.connection == Connection::kKNearest ? rule_.k : scratch_.size();
    std::vector<FmtArc>& out = arcs_[v];  // arcs_ is never resized: spans of other vertices stay valid
    out.reserve(std::min(limit, scratch_.size()));
    for (const Neighbor& nb : scratch_) {
      const auto u = static_cast<VertexId>(nb.id - vertices_.base);
      if (u == v) continue;
      if (out.size() == limit) break;
      out.push_back({u, nb.distance});
    }
  }

  const NearestNeighbors& nn_;
  BatchVertices vertices_;
  ConnectionRule rule_;
  bool all_pairs_;
  std::vector<std::vector<FmtArc>> arcs_;
  std::vector<std::uint8_t> known_;
  std::vector<Neighbor> scratch_;
  std::size_t queries_ = 0;
};

/// MPLB's guide: h(v), a lower bound on v's cost-to-go, and the cost to beat.
struct FmtGuide {
  std::span<const double> h;  // empty: no guide (plain FMT*)
  double bound = std::numeric_limits<double>::infinity();
};

/// What an expansion built.
struct FmtTree {
  std::vector<double> cost;      // cost-to-come; infinity: not in the tree
  std::vector<VertexId> parent;  // meaningful where cost is finite, start excepted
  bool solved = false;           // the goal was reached (and popped)
  std::size_t added = 0;         // vertices added besides the start = tree edges = valid LP calls
  std::size_t expanded = 0;      // vertices z processed
  std::size_t offers = 0;        // pairs (z, x), x unvisited: an upper bound on the LP calls
};

/// Runs the expansion over vertices 0 .. count - 1 from kStartVertex to
/// kGoalVertex. connect(y, x) is the LP on (state y, state x). Stops early,
/// not solved, when the deadline passes (polled once per z).
template <class Neighborhoods, class Connect>
FmtTree fmt_expand(std::size_t count, Neighborhoods& near, Connect&& connect, const FmtGuide& guide,
                   const Deadline& deadline) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  enum : std::uint8_t { kUnvisited, kOpen, kClosed, kJoining };  // kJoining: added during this z, opened after
  const auto h = [&](VertexId v) { return guide.h.empty() ? 0.0 : guide.h[v]; };

  FmtTree tree;
  tree.cost.assign(count, kInf);
  tree.parent.assign(count, kStartVertex);
  std::vector<std::uint8_t> state(count, kUnvisited);
  std::vector<std::vector<VertexId>> rejected(count);  // rejected[x]: parents y with (y, x) found invalid
  std::vector<VertexId> joining;
  using Entry = std::pair<double, VertexId>;  // (key, vertex): smallest key first, ties by id
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;

  tree.cost[kStartVertex] = 0.0;
  state[kStartVertex] = kOpen;
  open.push({h(kStartVertex), kStartVertex});
  while (!open.empty()) {
    const VertexId z = open.top().second;
    open.pop();  // every vertex is pushed once (no decrease-key in FMT*): no stale entries
    if (z == kGoalVertex) {
      tree.solved = true;
      break;
    }
    if (deadline.passed()) break;
    ++tree.expanded;
    for (const FmtArc& zx : near.of(z)) {
      const VertexId x = zx.to;
      if (state[x] != kUnvisited) continue;
      ++tree.offers;
      if (h(x) == kInf) continue;  // x cannot reach the goal
      // The cheapest open parent of x.
      VertexId y = kStartVertex;
      double best = kInf;
      for (const FmtArc& xy : near.of(x))
        if (state[xy.to] == kOpen && tree.cost[xy.to] + xy.cost < best) {
          best = tree.cost[xy.to] + xy.cost;
          y = xy.to;
        }
      if (best == kInf) continue;  // K-NN: z may not be among x's k nearest
      if (best + h(x) >= guide.bound) continue;
      std::vector<VertexId>& bad = rejected[x];
      if (std::find(bad.begin(), bad.end(), y) != bad.end()) continue;  // asked before: still invalid
      if (!connect(y, x)) {
        bad.push_back(y);
        continue;
      }
      tree.cost[x] = best;
      tree.parent[x] = y;
      state[x] = kJoining;
      joining.push_back(x);
      ++tree.added;
    }
    state[z] = kClosed;
    for (const VertexId x : joining) {
      state[x] = kOpen;
      open.push({tree.cost[x] + h(x), x});
    }
    joining.clear();
  }
  return tree;
}

/// The tree's start-goal path (empty when not solved).
inline RoadmapPath fmt_tree_path(const FmtTree& tree) {
  RoadmapPath path;
  if (!tree.solved) return path;
  path.cost = tree.cost[kGoalVertex];
  for (VertexId v = kGoalVertex; v != kStartVertex; v = tree.parent[v]) path.vertices.push_back(v);
  path.vertices.push_back(kStartVertex);
  std::reverse(path.vertices.begin(), path.vertices.end());
  return path;
}

}  // namespace nncd
