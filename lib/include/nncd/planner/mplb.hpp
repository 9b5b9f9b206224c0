#pragma once
// MPLB, motion planning using lower bounds (Salzman and Halperin,
// "Asymptotically-optimal motion planning using lower bounds on cost", ICRA
// 2015; the paper's Sec. 4.2, Fig. 1, Table 2): an anytime FMT* over
// growing batches of the same sample sequence, each batch guided by lower
// bounds on the cost-to-go computed with NN and graph search only.
//
//   mplb(space, start, goal, nn, store, cd, lp, options, time_graph)
//
// Arguments as sprm_star() (sprm_star.hpp). What it does:
//  1. Samples. Exactly sPRM*'s vertices (sample_batch_vertices(): CD on
//     start and goal, then once per sample, options.samples of them). The
//     samples are drawn once; every batch uses a prefix of them.
//  2. Batches (mplb_batch_sizes()): the prefixes of n/2^j samples for
//     j = J, ..., 1, 0, halving n while at least kMplbFirstBatch samples
//     remain (n = options.samples; n < 2 kMplbFirstBatch: one batch of n).
//     Batch sizes double, so the work of all batches is about twice the
//     last one's (Table 2's #R-NN ~ 2n). The last batch has all n samples.
//  3. Per batch of n_b vertices (prefix vertices 0 .. n_b - 1, so vertex ids
//     and states are the same in every batch):
//     a. rule = the batch rule at n_b (Eq. 1 radius / k_n; the Sec. 5.3
//        projection decided once, at the last batch's n).
//     b. NN: the index is rebuilt over the prefix (one build()), then R-NN
//        makes one AP call over it (options.neighborhoods = all-pairs or
//        auto, the default) or, like K-NN, queries each vertex once, in vertex order,
//        as FMT* queries it (FmtNeighborhoods). No LP. G = the RGG of the batch = the
//        symmetric closure of these neighbourhoods: for R-NN they are
//        symmetric already; for K-NN it is sPRM*'s edge set (v in knn(u) or
//        u in knn(v)).
//     c. Inside time_graph: G's adjacency, then h(v) = the shortest-path
//        distance from v to the goal in G (Dijkstra from the goal). The
//        expansion runs on G, so h is a lower bound on v's cost-to-go in
//        the tree's roadmap (the LP-valid subgraph of G), and it is
//        consistent: h(u) <= c(u, v) + h(v) on every edge.
//     d. If h(start) >= best (infinite when start and goal are disconnected
//        in G) the batch cannot improve on the best path: skip it.
//     e. The FMT* expansion (fmt_expansion.hpp) over G's neighbourhoods
//        (K-NN: the symmetric closure, not FMT*'s directed lists: with the
//        A* order below the directed lists leave far more vertices blocked
//        by the lazy rule -- measured, grid3d knn at n = 4000 unsolved on
//        seeds 1-3 -- and the closure is what h is computed on),
//        guided: open set ordered by cost-to-come + h, a vertex is not
//        added (and no LP is asked) when h is infinite or cost + h >= best.
//        A goal reached thus costs less than best: it becomes the best path.
//  4. LP answers are kept across batches (a pair (y, x) of vertex ids is
//     the same pair of states in every batch): each distinct (y, x) is asked
//     at most once in the whole run, as lp.valid_motion(state y, state x,
//     MotionLabel::kPlain), y in the tree and x joining it.
//
// Counts: CD once per sample (+2); NN: one build() per batch and one AP
// call (R-NN) or one query per vertex (per-vertex R-NN within / K-NN
// nearest_k, as FMT*'s) per batch; LP: one per
// expansion connection attempt whose pair was not asked in an earlier
// batch; time_graph: once per batch (K-NN's closure and the lower bounds).
// Neither the expansion's heap nor LP-cache look-ups are timed.
//
// On equality with FMT*: MPLB's last batch is not FMT*'s run on the same
// samples. With the A* order a vertex x can be reached, and connected for
// good (FMT* never rewires), before the vertex that would have been its
// best parent under FMT*'s cost order is open; conversely an open vertex of
// low cost across an obstacle can stay the argmin longer (a cost order
// would have closed it), so the lazy rule blocks more often. And earlier
// batches, with a larger radius, may find a path that no search on the last
// batch's RGG can. Neither planner's cost bounds the other's on a given
// sample set; on the test problems MPLB's mean cost is within a few percent
// of FMT*'s, usually equal or lower, with fewer LP calls. What holds:
// every batch's path is a path of LP-valid edges of that batch's G, so its
// cost is at least that batch's sPRM* optimum; h never exceeds the
// cost-to-go in sPRM*'s roadmap of the batch; later batches only replace
// the best path by a cheaper one.
//
// Result: the best path over the batches (cost a sum of true distances);
// edges = the tree edges of the batch that found it (0 when none did);
// vertices and radius / k = the last batch's (all vertices, unless the time
// limit stopped the schedule). Not solved when start or goal is invalid, or
// no batch reached the goal. Time limit: sampling is cut as
// in sPRM* (batches are then the prefixes that were drawn, the last one all
// of them), no batch starts after it passes, and a running expansion stops
// at its next vertex (that batch then gives nothing).

#include <algorithm>
#include <cstdint>
#include <limits>
#include <queue>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "nncd/core/registry.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/planner/batch_roadmap.hpp"
#include "nncd/planner/fmt_expansion.hpp"

namespace nncd {

/// The smallest batch MPLB starts from (samples drawn, not vertices).
inline constexpr std::size_t kMplbFirstBatch = 100;

/// Sample counts of MPLB's batches, increasing, the last = samples (see
/// the header comment; {0} for 0 samples: start and goal alone).
inline std::vector<std::size_t> mplb_batch_sizes(std::size_t samples) {
  std::vector<std::size_t> sizes;
  for (std::size_t m = samples;; m /= 2) {
    sizes.insert(sizes.begin(), m);
    if (m / 2 < kMplbFirstBatch) break;
  }
  return sizes;
}

/// An RGG as per-vertex neighbourhoods, for fmt_expand() and the bounds.
struct FmtGraph {
  std::vector<std::vector<FmtArc>> arcs;
  std::span<const FmtArc> of(VertexId v) const { return arcs[v]; }
};

/// Shortest-path distances to `goal` over the `count` vertices of `graph`
/// (anything with of(v), as fmt_expand() takes; Dijkstra; infinity when
/// disconnected): MPLB's lower bounds h. An arc v -> u of of(v) is read as
/// the edge u -> v of a path to the goal: the way the expansion uses it (u a
/// parent of v), so h(u) <= c(u, v) + h(v) holds on every arc.
template <class Graph>
std::vector<double> mplb_lower_bounds(Graph& graph, std::size_t count, VertexId goal) {
  std::vector<double> d(count, std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, VertexId>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  d[goal] = 0.0;
  open.push({0.0, goal});
  while (!open.empty()) {
    const auto [du, u] = open.top();
    open.pop();
    if (du > d[u]) continue;  // stale entry
    for (const FmtArc& a : graph.of(u))
      if (du + a.cost < d[a.to]) {
        d[a.to] = du + a.cost;
        open.push({d[a.to], a.to});
      }
  }
  return d;
}

namespace mplb_detail {

// CD as the caller's, recording each answer so that the vertex count of
// every sample prefix is known (answers 0 and 1: start and goal).
template <class Cd>
struct RecordingCd {
  Cd& inner;
  std::vector<std::uint8_t> answers;
  bool valid(const double* s) {
    const bool ok = inner.valid(s);
    answers.push_back(ok ? 1 : 0);
    return ok;
  }
};

// Vertices of the batch drawn from the first `samples` samples.
inline BatchVertices prefix(const BatchVertices& all, const std::vector<std::uint8_t>& answers, std::size_t samples) {
  BatchVertices out = all;
  out.count = 2;
  for (std::size_t i = 0; i < samples; ++i) out.count += answers[2 + i];
  return out;
}

// Queries every vertex's neighbourhood once, in vertex order (stopping
// when the deadline passes).
inline void query_all(FmtNeighborhoods& near, std::size_t count, const Deadline& deadline) {
  for (std::size_t v = 0; v < count; ++v) {
    if (deadline.passed()) return;
    near.of(static_cast<VertexId>(v));
  }
}

// The symmetric closure of the (already queried) K-NN neighbourhoods:
// O(n k^2); R-NN neighbourhoods are symmetric already and are used as they
// are (a closure would cost O(n deg^2) for nothing).
inline FmtGraph closure(FmtNeighborhoods& near, std::size_t count) {
  FmtGraph g;
  g.arcs.resize(count);
  for (VertexId u = 0; u < count; ++u) {
    for (const FmtArc& a : near.of(u)) {
      g.arcs[u].push_back(a);
      const std::span<const FmtArc> back = near.of(a.to);
      const bool mutual = std::any_of(back.begin(), back.end(), [&](const FmtArc& b) { return b.to == u; });
      if (!mutual) g.arcs[a.to].push_back({u, a.cost});  // the arc of {u, a.to} a.to's list lacks
    }
  }
  return g;
}

}  // namespace mplb_detail

template <Space S, class Cd, class Lp, class GraphTimer>
PlannerResult mplb(const S& space, const std::vector<double>& start, const std::vector<double>& goal,
                   NearestNeighbors& nn, StateStore& store, Cd& cd, Lp& lp, const PlannerOptions& options,
                   GraphTimer&& time_graph) {
  const Deadline deadline(options.time_limit_s);
  PlannerResult result;
  mplb_detail::RecordingCd<Cd> recording{cd, {}};
  const BatchVertices all = sample_batch_vertices(space, start, goal, store, recording, options, deadline);
  if (!all.endpoints_valid) return result;
  const std::size_t drawn = recording.answers.size() - 2;  // < options.samples when the deadline cut sampling
  const ConnectionSchedule schedule(space, options, all.count);

  // LP answers by (y, x), for all batches.
  std::unordered_map<std::uint64_t, bool> answered;
  const auto connect = [&](VertexId y, VertexId x) {
    const std::uint64_t key = (static_cast<std::uint64_t>(y) << 32) | x;
    const auto [it, fresh] = answered.try_emplace(key, false);
    if (fresh) it->second = lp.valid_motion(store[all.base + y], store[all.base + x], MotionLabel::kPlain);
    return it->second;
  };

  // The schedule over what was drawn: a cut sampling run ends with all of it.
  std::vector<std::size_t> sizes = mplb_batch_sizes(options.samples);
  for (std::size_t& m : sizes) m = std::min(m, drawn);
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());

  double best = std::numeric_limits<double>::infinity();
  for (const std::size_t samples : sizes) {
    if (deadline.passed()) break;
    const BatchVertices batch = mplb_detail::prefix(all, recording.answers, samples);
    const ConnectionRule rule = batch_rule(schedule, batch.count);
    result.vertices = batch.count;
    result.radius = rule.radius;
    result.k = rule.k;

    index_batch_vertices(nn, batch, rule);
    FmtNeighborhoods near(nn, batch, rule, options.neighborhoods);
    mplb_detail::query_all(near, batch.count, deadline);
    if (deadline.passed()) break;  // else the closure would query the rest
    const bool knn = rule.connection == Connection::kKNearest;
    FmtGraph closure;  // K-NN only
    std::vector<double> h;
    time_graph([&] {
      if (knn) closure = mplb_detail::closure(near, batch.count);
      h = knn ? mplb_lower_bounds(closure, batch.count, kGoalVertex)
              : mplb_lower_bounds(near, batch.count, kGoalVertex);
    });
    if (h[kStartVertex] >= best) continue;  // no path of this G beats the best one

    const FmtGuide guide{h, best};
    const FmtTree tree = knn ? fmt_expand(batch.count, closure, connect, guide, deadline)
                             : fmt_expand(batch.count, near, connect, guide, deadline);
    if (!tree.solved) continue;
    best = tree.cost[kGoalVertex];  // < the previous best: the guide pruned everything else
    result.edges = tree.added;
    write_path(fmt_tree_path(tree), store, batch, result);
  }
  return result;
}

/// mplb in the planner registry (planner/registry.hpp).
struct MplbPlanner {
  static constexpr const char* name = "mplb";
  static ComponentInfo info() {
    return {name, "MPLB: anytime FMT* over growing batches, guided by cost-to-go lower bounds", {"batch"}, {}};
  }
  template <class... Args>
  static PlannerResult run(Args&&... args) {
    return mplb(std::forward<Args>(args)...);
  }
};

}  // namespace nncd
