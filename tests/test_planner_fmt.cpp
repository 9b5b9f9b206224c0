// FMT* and MPLB: they solve the paper's easy problems with every connection
// scheme, every returned path survives an independent fine check, runs are
// reproducible, costs improve with n, the radius is the volume module's,
// and the primitives are called as each algorithm says: CD once per sample,
// each neighbourhood queried at most once (FMT*) / once per vertex per batch
// (MPLB), LP only on (tree vertex, joining vertex) pairs of the RGG, each
// at most once. FMT*'s cost is never below sPRM*'s optimum on the same
// samples; MPLB's lower bounds never exceed the valid roadmap's
// cost-to-go. The shared expansion is checked step by step on small graphs.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <set>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "nncd/collision/checker.hpp"
#include "nncd/core/rng.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/planner/fmt_expansion.hpp"
#include "nncd/planner/fmt_star.hpp"
#include "nncd/planner/mplb.hpp"
#include "nncd/planner/sprm_star.hpp"
#include "nncd/scenario/problem_space.hpp"
#include "nncd/scenario/scenario.hpp"
#include "nncd/space/euclidean.hpp"
#include "nncd/volume/radius.hpp"
#include "planner_fixtures.hpp"

namespace nncd {

namespace {

using namespace testing_planners;

enum class Planner { kFmt, kMplb, kSprm };

const char* planner_name(Planner p) {
  switch (p) {
    case Planner::kFmt:
      return "fmt_star";
    case Planner::kMplb:
      return "mplb";
    case Planner::kSprm:
      return "sprm_star";
  }
  return "?";
}

void PrintTo(Planner p, std::ostream* os) { *os << planner_name(p); }

// Forwards to an index and records the store id of every query's state,
// grouped by build() (MPLB rebuilds once per batch).
class RecordingIndex final : public NearestNeighbors {
 public:
  explicit RecordingIndex(NearestNeighbors& inner) : NearestNeighbors(inner.store()), inner_(inner) {}

  std::string name() const override { return inner_.name(); }
  bool exact() const override { return inner_.exact(); }
  bool supports(NnQuery q) const override { return inner_.supports(q); }
  void build(std::span<const Id> ids) override {
    inner_.build(ids);
    builds.push_back(ids.size());
    queried.emplace_back();
    all_pairs.push_back(0);
  }
  void insert(Id id) override { inner_.insert(id); }
  bool remove(Id id) override { return inner_.remove(id); }
  void clear() override { inner_.clear(); }
  std::size_t size() const override { return inner_.size(); }
  void nearest_k(const double* q, std::size_t k, std::vector<Neighbor>& out) const override {
    record(q);
    inner_.nearest_k(q, k, out);
  }
  void within(const double* q, double r, std::vector<Neighbor>& out) const override {
    record(q);
    inner_.within(q, r, out);
  }
  void all_pairs_within(double r, std::vector<NeighborPair>& out) const override {
    EXPECT_FALSE(all_pairs.empty()) << "AP before build";
    if (!all_pairs.empty()) ++all_pairs.back();
    inner_.all_pairs_within(r, out);
  }
  void list(std::vector<Id>& out) const override { inner_.list(out); }

  std::vector<std::size_t> builds;
  mutable std::vector<std::vector<Id>> queried;  // per build: the ids queried, in order
  mutable std::vector<int> all_pairs;            // per build: AP calls

 private:
  void record(const double* q) const {
    ASSERT_FALSE(queried.empty()) << "query before build";
    queried.back().push_back(static_cast<Id>((q - store()[0]) / store().state_size()));
  }

  NearestNeighbors& inner_;
};

struct PlanRun {
  PlannerResult result;
  std::uint64_t cd_calls = 0;
  std::vector<std::array<Id, 2>> lp_asked;  // as asked: (y, x) for FMT*/MPLB, (u, v) u < v for sPRM*
  std::vector<bool> lp_answers;
  std::vector<std::vector<double>> states;  // the store after the run
  std::vector<std::size_t> builds;
  std::vector<std::vector<Id>> nn_queried;
  std::vector<int> nn_all_pairs;  // per build
  int graph_calls = 0;
};

PlanRun run_planner(Planner planner, const Problem& problem, const PlannerOptions& options,
                    const std::string& backend = "kd_tree") {
  return with_problem_space(problem, [&](const auto& space) {
    CheckerOptions inflated;
    inflated.margin = safe_margin(problem, space, options);
    const auto checker = problem.make_checker({}, inflated);
    StateStore store(space.state_size());
    const auto index = make_index(backend, space, store);
    RecordingIndex nn(*index);
    CountingChecker cd{*checker};
    DiscreteMotionValidator motion(space, *checker, options.spacing);
    RecordingLp<decltype(motion)> lp{motion, store, {}, {}};
    PlanRun run;
    const auto time_graph = [&](auto&& f) {
      ++run.graph_calls;
      f();
    };
    const auto& s = problem.start;
    const auto& g = problem.goal;
    switch (planner) {
      case Planner::kFmt:
        run.result = fmt_star(space, s, g, nn, store, cd, lp, options, time_graph);
        break;
      case Planner::kMplb:
        run.result = mplb(space, s, g, nn, store, cd, lp, options, time_graph);
        break;
      case Planner::kSprm:
        run.result = sprm_star(space, s, g, nn, store, cd, lp, options, time_graph);
        break;
    }
    run.cd_calls = cd.calls;
    run.lp_asked = lp.asked;
    run.lp_answers = lp.answers;
    run.builds = nn.builds;
    run.nn_queried = nn.queried;
    run.nn_all_pairs = nn.all_pairs;
    for (std::size_t i = 0; i < store.size(); ++i)
      run.states.emplace_back(store[static_cast<Id>(i)], store[static_cast<Id>(i)] + store.state_size());
    return run;
  });
}

// ---- solves ----------------------------------------------------------------

struct Case {
  std::string scenario;
  std::size_t samples;
  double resolution = 0.01;
  // Seeds 1 .. seeds are tried; at least one must solve, every path found
  // must pass the check (see the Scenes instantiation).
  int seeds = 1;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.scenario << " n=" << c.samples << " res=" << c.resolution; }

class FmtSolves : public testing::TestWithParam<std::tuple<Planner, Connection, Case>> {};

TEST_P(FmtSolves, EasyProblemsWithAValidPath) {
  const auto [planner, connection, c] = GetParam();
  const Problem problem = make_scenario(c.scenario);
  PlannerOptions options = options_for(c.samples, connection);
  options.spacing = MotionSpacing::resolution(c.resolution);
  PlanRun run = run_planner(planner, problem, options);
  for (int seed = 2; seed <= c.seeds && !run.result.solved; ++seed) {
    options.seed = static_cast<std::uint64_t>(seed);
    run = run_planner(planner, problem, options);
  }
  expect_valid_path(problem, options, run.result);
  EXPECT_EQ(run.result.vertices, run.states.size());
  EXPECT_EQ(run.cd_calls, options.samples + 2);
  if (connection == Connection::kKNearest) {
    EXPECT_GT(run.result.k, 0u);
    EXPECT_EQ(run.result.radius, 0.0);
  } else {
    EXPECT_GT(run.result.radius, 0.0);
    EXPECT_EQ(run.result.k, 0u);
  }
  // The tree has an edge per vertex it reached besides the start, and the
  // path is in it.
  EXPECT_GE(run.result.edges + 1, run.result.path.size());
}

std::string case_name(const testing::TestParamInfo<FmtSolves::ParamType>& info) {
  const auto& [planner, connection, c] = info.param;
  std::string name = std::string(planner_name(planner))
                         .append("_")
                         .append(connection_name(connection))
                         .append("_")
                         .append(c.scenario)
                         .append("_n")
                         .append(std::to_string(c.samples));
  return test_name(name);
}

INSTANTIATE_TEST_SUITE_P(
    Hypercube, FmtSolves,
    testing::Combine(testing::Values(Planner::kFmt, Planner::kMplb),
                     testing::Values(Connection::kRadius, Connection::kKNearest, Connection::kRadiusHeuristic),
                     testing::Values(Case{"hypercube:d=2,mu=0.25", 300}, Case{"hypercube:d=4,mu=0.25", 1000})),
    case_name);

// As test_planner_prm: 0.2% LP resolution in cubicles (the LP-safe
// inflation leaves too little free space at 1%), and on SE(3) the Sec. 5.3
// radius leaves these small roadmaps disconnected, so the heuristic is not
// asked to solve there. Unlike sPRM*, FMT*'s lazy rule (one LP per vertex
// reached, no second-best parent) can leave a narrow passage of a roadmap
// this small unconnected (FMT* is asymptotically optimal, not complete at a
// fixed n; measured: FMT* rnn fails cubicles at n = 2000 seed 1), hence up
// to three seeds. MPLB's A* order blocks more often (mplb.hpp): with K-NN in
// cubicles it needs n = 3000 (n = 1000: first solved at seed 6).
INSTANTIATE_TEST_SUITE_P(
    Scenes, FmtSolves,
    testing::Combine(testing::Values(Planner::kFmt, Planner::kMplb), testing::Values(Connection::kRadius),
                     testing::Values(Case{"cubicles:robots=1", 1000, 0.002, 3}, Case{"grid3d:cells=1", 4000, 0.01, 3})),
    case_name);

// One planar robot among ten random polygons (SE(2)): every scheme.
INSTANTIATE_TEST_SUITE_P(
    Polygons, FmtSolves,
    testing::Combine(testing::Values(Planner::kFmt, Planner::kMplb),
                     testing::Values(Connection::kRadius, Connection::kKNearest, Connection::kRadiusHeuristic),
                     testing::Values(Case{"random_polygons:robots=1,polygons=10", 1000, 0.002, 3})),
    case_name);
INSTANTIATE_TEST_SUITE_P(ScenesFmtKnn, FmtSolves,
                         testing::Combine(testing::Values(Planner::kFmt), testing::Values(Connection::kKNearest),
                                          testing::Values(Case{"cubicles:robots=1", 1000, 0.002, 3},
                                                          Case{"grid3d:cells=1", 4000, 0.01, 3})),
                         case_name);
INSTANTIATE_TEST_SUITE_P(ScenesMplbKnn, FmtSolves,
                         testing::Combine(testing::Values(Planner::kMplb), testing::Values(Connection::kKNearest),
                                          testing::Values(Case{"cubicles:robots=1", 3000, 0.002, 3},
                                                          Case{"grid3d:cells=1", 4000, 0.01, 3})),
                         case_name);

// ---- brute-force references (R^d) --------------------------------------------

double dist_l2(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

using Adjacency = std::vector<std::vector<std::pair<Id, double>>>;

// The R-NN graph at radius r over `states`.
Adjacency rgg(const std::vector<std::vector<double>>& states, double r) {
  Adjacency adj(states.size());
  for (Id i = 0; i < states.size(); ++i)
    for (Id j = i + 1; j < states.size(); ++j) {
      const double d = dist_l2(states[i], states[j]);
      if (d <= r) {
        adj[i].push_back({j, d});
        adj[j].push_back({i, d});
      }
    }
  return adj;
}

// The k nearest others of vertex i (ties by id, as the index orders them).
std::vector<Id> k_nearest(const std::vector<std::vector<double>>& states, Id i, std::size_t k) {
  std::vector<std::pair<double, Id>> by_distance;
  for (Id j = 0; j < states.size(); ++j)
    if (j != i) by_distance.push_back({dist_l2(states[i], states[j]), j});
  std::sort(by_distance.begin(), by_distance.end());
  std::vector<Id> out;
  for (std::size_t m = 0; m < k && m < by_distance.size(); ++m) out.push_back(by_distance[m].second);
  return out;
}

std::vector<double> dijkstra(const Adjacency& adj, Id source) {
  std::vector<double> d(adj.size(), kInf);
  using Item = std::pair<double, Id>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  d[source] = 0.0;
  open.push({0.0, source});
  while (!open.empty()) {
    const auto [du, u] = open.top();
    open.pop();
    if (du > d[u]) continue;
    for (const auto& [v, c] : adj[u])
      if (du + c < d[v]) {
        d[v] = du + c;
        open.push({d[v], v});
      }
  }
  return d;
}

// sPRM*'s roadmap: the edges its LP found valid.
Adjacency valid_roadmap(const PlanRun& sprm) {
  Adjacency adj(sprm.states.size());
  for (std::size_t i = 0; i < sprm.lp_asked.size(); ++i)
    if (sprm.lp_answers[i]) {
      const auto [u, v] = sprm.lp_asked[i];
      const double d = dist_l2(sprm.states[u], sprm.states[v]);
      adj[u].push_back({v, d});
      adj[v].push_back({u, d});
    }
  return adj;
}

// The invariants of the expansion's LP calls (fmt_expansion.hpp): each pair
// at most once; y already in the tree and x not yet; one valid call per
// vertex added (= tree edges); `edge(y, x)` says whether the pair is an
// edge of the neighbourhood graph.
template <class EdgeFn>
void expect_fmt_lp_structure(const PlanRun& run, EdgeFn&& edge) {
  const std::set<std::array<Id, 2>> distinct(run.lp_asked.begin(), run.lp_asked.end());
  EXPECT_EQ(distinct.size(), run.lp_asked.size()) << "a pair was checked twice";
  std::set<Id> in_tree{0};  // the start (store id 0: the store starts empty)
  for (std::size_t i = 0; i < run.lp_asked.size(); ++i) {
    const auto [y, x] = run.lp_asked[i];
    ASSERT_TRUE(in_tree.count(y)) << "LP call " << i << ": the parent is not in the tree";
    ASSERT_FALSE(in_tree.count(x)) << "LP call " << i << ": the vertex is already in the tree";
    ASSERT_TRUE(edge(y, x)) << "LP call " << i << " is not a neighbourhood edge";
    if (run.lp_answers[i]) in_tree.insert(x);
  }
  EXPECT_EQ(in_tree.size() - 1, run.result.edges);
}

// ---- counts: FMT* ------------------------------------------------------------

// The run the count tests read: R-NN on the 4-d hypercube, seed 3, its
// neighbourhoods found `how`.
constexpr std::size_t kCountedSamples = 800;
PlanRun counted_run(Planner planner, BatchNeighbors how) {
  PlannerOptions options = options_for(kCountedSamples, Connection::kRadius, 3);
  options.neighborhoods = how;
  return run_planner(planner, make_scenario("hypercube:d=4,mu=0.25"), options);
}

TEST(FmtStar, CdOncePerSampleNeighbourhoodsOnceLpOnRggEdges) {
  for (BatchNeighbors how : {BatchNeighbors::kAllPairs, BatchNeighbors::kPerVertex}) {
    SCOPED_TRACE(batch_neighbors_name(how));
    const PlanRun run = counted_run(Planner::kFmt, how);
    ASSERT_TRUE(run.result.solved);
    EXPECT_EQ(run.cd_calls, kCountedSamples + 2);
    ASSERT_EQ(run.builds, (std::vector<std::size_t>{run.states.size()}));
    // One AP call, or each vertex's neighbourhood at most once.
    const std::vector<Id>& queried = run.nn_queried.front();
    EXPECT_EQ(run.nn_all_pairs.front(), how == BatchNeighbors::kAllPairs ? 1 : 0);
    if (how == BatchNeighbors::kAllPairs) {
      EXPECT_TRUE(queried.empty());
    } else {
      EXPECT_EQ(std::set<Id>(queried.begin(), queried.end()).size(), queried.size());
      EXPECT_GT(queried.size(), run.states.size() / 4);
      EXPECT_LE(queried.size(), run.states.size());
    }
    EXPECT_EQ(run.graph_calls, 0);
    const Adjacency g = rgg(run.states, run.result.radius);
    expect_fmt_lp_structure(run, [&](Id y, Id x) {
      return std::any_of(g[y].begin(), g[y].end(), [&](const auto& a) { return a.first == x; });
    });
    // O(n) LP calls (Janson et al., Lemma C.2), far fewer than the RGG's edges.
    std::size_t rgg_edges = 0;
    for (const auto& a : g) rgg_edges += a.size();
    rgg_edges /= 2;
    EXPECT_LE(run.lp_asked.size(), 2 * run.states.size());
    EXPECT_LT(run.lp_asked.size() * 5, rgg_edges);
  }
}

TEST(FmtStar, KNearestParentsAreAmongTheVertexsOwnKNearest) {
  const Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  const PlannerOptions options = options_for(400, Connection::kKNearest, 2);
  const PlanRun run = run_planner(Planner::kFmt, problem, options);
  ASSERT_TRUE(run.result.solved);
  const std::size_t n = run.states.size();
  EXPECT_EQ(run.result.k, std::min<std::size_t>(static_cast<std::size_t>(k_n(2, static_cast<double>(n))), n - 1));
  const auto& queried = run.nn_queried.front();
  EXPECT_EQ(std::set<Id>(queried.begin(), queried.end()).size(), queried.size());
  // z offers x when x is among z's k nearest; x's parent is among x's own.
  expect_fmt_lp_structure(run, [&](Id y, Id x) {
    const std::vector<Id> near = k_nearest(run.states, x, run.result.k);
    return std::find(near.begin(), near.end(), y) != near.end();
  });
}

// FMT* searches a subgraph of sPRM*'s valid roadmap on the same vertices
// (same seed, same rule; K-NN: x's own k nearest are within sPRM*'s
// symmetric closure), so it cannot beat sPRM*'s optimum; each path edge is
// a valid sPRM* edge. (Seeds where sPRM* itself solves at eta = 1.)
TEST(FmtStar, NeverBeatsSprmsOptimumOnTheSameSamples) {
  for (Connection connection : {Connection::kRadius, Connection::kKNearest})
    for (const char* spec : {"hypercube:d=2,mu=0.25", "hypercube:d=4,mu=0.25"})
      for (std::uint64_t seed : {1, 3, 5}) {
        SCOPED_TRACE(std::string(spec)
                         .append(" ")
                         .append(connection_name(connection))
                         .append(" seed ")
                         .append(std::to_string(seed)));
        const Problem problem = make_scenario(spec);
        const PlannerOptions options = options_for(600, connection, seed);
        const PlanRun fmt = run_planner(Planner::kFmt, problem, options);
        const PlanRun sprm = run_planner(Planner::kSprm, problem, options);
        ASSERT_TRUE(fmt.result.solved);
        ASSERT_TRUE(sprm.result.solved);
        EXPECT_EQ(fmt.states, sprm.states);
        EXPECT_EQ(fmt.result.radius, sprm.result.radius);
        EXPECT_EQ(fmt.result.k, sprm.result.k);
        EXPECT_GE(fmt.result.cost, sprm.result.cost - 1e-9);
        EXPECT_LT(fmt.result.cost, 1.1 * sprm.result.cost);  // and not far from it
        EXPECT_LT(fmt.lp_asked.size() * 3, sprm.lp_asked.size());
        std::set<std::array<Id, 2>> valid;
        for (std::size_t i = 0; i < sprm.lp_asked.size(); ++i)
          if (sprm.lp_answers[i]) valid.insert(sprm.lp_asked[i]);
        const auto id = [&](const std::vector<double>& s) {
          return static_cast<Id>(std::find(fmt.states.begin(), fmt.states.end(), s) - fmt.states.begin());
        };
        for (std::size_t i = 0; i + 1 < fmt.result.path.size(); ++i) {
          const Id a = id(fmt.result.path[i]), b = id(fmt.result.path[i + 1]);
          EXPECT_TRUE(valid.count({std::min(a, b), std::max(a, b)})) << "path edge " << i;
        }
      }
}

// ---- counts: MPLB ------------------------------------------------------------

TEST(Mplb, BatchScheduleDoublesUpToN) {
  EXPECT_EQ(mplb_batch_sizes(0), (std::vector<std::size_t>{0}));
  EXPECT_EQ(mplb_batch_sizes(150), (std::vector<std::size_t>{150}));
  EXPECT_EQ(mplb_batch_sizes(199), (std::vector<std::size_t>{199}));
  EXPECT_EQ(mplb_batch_sizes(200), (std::vector<std::size_t>{100, 200}));
  EXPECT_EQ(mplb_batch_sizes(1000), (std::vector<std::size_t>{125, 250, 500, 1000}));
  for (std::size_t n : {1u, 99u, 100u, 4000u, 12345u}) {
    const std::vector<std::size_t> s = mplb_batch_sizes(n);
    EXPECT_EQ(s.back(), n);
    EXPECT_TRUE(s.size() == 1 || s.front() >= kMplbFirstBatch);
    for (std::size_t i = 1; i < s.size(); ++i) EXPECT_EQ(s[i] / 2, s[i - 1]);
  }
}

TEST(Mplb, CdOncePerSampleNnOncePerVertexPerBatchLpPairsOnce) {
  for (BatchNeighbors how : {BatchNeighbors::kAllPairs, BatchNeighbors::kPerVertex}) {
    SCOPED_TRACE(batch_neighbors_name(how));
    const PlanRun run = counted_run(Planner::kMplb, how);
    ASSERT_TRUE(run.result.solved);
    EXPECT_EQ(run.cd_calls, kCountedSamples + 2);
    const std::vector<std::size_t> sizes = mplb_batch_sizes(kCountedSamples);
    ASSERT_EQ(run.builds.size(), sizes.size());
    EXPECT_EQ(run.graph_calls, static_cast<int>(sizes.size()));  // one lower-bound search per batch
    EXPECT_EQ(run.builds.back(), run.states.size());
    for (std::size_t b = 0; b < run.builds.size(); ++b) {
      SCOPED_TRACE(b);
      if (b > 0) {
        EXPECT_GT(run.builds[b], run.builds[b - 1]);
      }
      // One AP call, or every vertex of the prefix once, in vertex order.
      std::vector<Id> expected(how == BatchNeighbors::kAllPairs ? 0 : run.builds[b]);
      for (Id v = 0; v < expected.size(); ++v) expected[v] = v;
      EXPECT_EQ(run.nn_queried[b], expected);
      EXPECT_EQ(run.nn_all_pairs[b], how == BatchNeighbors::kAllPairs ? 1 : 0);
    }
    // Across all batches each (y, x) once; each a pair of the RGG of some batch.
    const std::set<std::array<Id, 2>> distinct(run.lp_asked.begin(), run.lp_asked.end());
    EXPECT_EQ(distinct.size(), run.lp_asked.size());
    // The first batch has the largest radius: no pair is longer.
    const RealVector space(4);
    const double r_first = connection_radius(space.atoms(), static_cast<double>(run.builds.front()), 1.0).r_n;
    for (const auto& [y, x] : run.lp_asked) EXPECT_LE(dist_l2(run.states[y], run.states[x]), r_first);
    EXPECT_LT(run.lp_asked.size(), 2 * run.states.size());
    EXPECT_EQ(run.result.vertices, run.states.size());
  }
}

// h is exactly the shortest distance to the goal in the RGG (checked with
// an independent Dijkstra), and never more than the cost-to-go in sPRM*'s
// valid roadmap on the same vertices: a lower bound.
TEST(Mplb, LowerBoundsAreRggDistancesBelowTheValidRoadmapsCostToGo) {
  for (const char* spec : {"hypercube:d=2,mu=0.25", "hypercube:d=4,mu=0.25"}) {
    SCOPED_TRACE(spec);
    const Problem problem = make_scenario(spec);
    const PlannerOptions options = options_for(600, Connection::kRadius, 1);
    const PlanRun sprm = run_planner(Planner::kSprm, problem, options);
    ASSERT_TRUE(sprm.result.solved);
    const Adjacency g = rgg(sprm.states, sprm.result.radius);
    FmtGraph graph;
    graph.arcs.resize(g.size());
    for (Id u = 0; u < g.size(); ++u)
      for (const auto& [v, c] : g[u]) graph.arcs[u].push_back({v, c});
    const std::vector<double> h = mplb_lower_bounds(graph, graph.arcs.size(), kGoalVertex);
    const std::vector<double> reference = dijkstra(g, 1);
    const std::vector<double> valid = dijkstra(valid_roadmap(sprm), 1);
    ASSERT_EQ(h.size(), sprm.states.size());
    std::size_t strictly_below = 0;
    for (std::size_t v = 0; v < h.size(); ++v) {
      if (reference[v] == kInf) {
        EXPECT_EQ(h[v], kInf);
      } else {
        EXPECT_NEAR(h[v], reference[v], 1e-12);
      }
      EXPECT_LE(h[v], valid[v] + 1e-12);
      if (h[v] < valid[v] - 1e-9) ++strictly_below;
    }
    EXPECT_NEAR(valid[0], sprm.result.cost, 1e-9);
    EXPECT_GT(strictly_below, 0u) << "the obstacle should make some bounds strict";
  }
}

// K-NN: G is the symmetric closure of each vertex's own k nearest (sPRM*'s
// edge set), each arc once per direction, its cost the true distance; one
// NN query per vertex.
TEST(Mplb, KNearestGraphIsTheSymmetricClosure) {
  const RealVector space(2);
  StateStore store(2);
  Rng rng(7);
  std::vector<std::vector<double>> states;
  for (int i = 0; i < 80; ++i) {
    states.push_back({rng.uniform01(), rng.uniform01()});
    store.add(states.back().data());
  }
  const auto nn = make_index("kd_tree", space, store);
  const BatchVertices vertices{true, 0, store.size()};
  ConnectionRule rule;
  rule.connection = Connection::kKNearest;
  rule.k = 4;
  index_batch_vertices(*nn, vertices, rule);
  FmtNeighborhoods near(*nn, vertices, rule, BatchNeighbors::kAllPairs);  // K-NN: per vertex anyway
  mplb_detail::query_all(near, vertices.count, Deadline(0));
  EXPECT_EQ(near.queries(), vertices.count);
  const FmtGraph g = mplb_detail::closure(near, vertices.count);
  EXPECT_EQ(near.queries(), vertices.count);  // the closure reads the cache
  std::set<std::array<Id, 2>> expected, arcs;
  std::size_t arc_count = 0;
  for (Id i = 0; i < states.size(); ++i)
    for (Id j : k_nearest(states, i, rule.k)) {
      expected.insert({i, j});
      expected.insert({j, i});
    }
  for (VertexId u = 0; u < g.arcs.size(); ++u)
    for (const FmtArc& a : g.arcs[u]) {
      arcs.insert({u, a.to});
      ++arc_count;
      EXPECT_NEAR(a.cost, dist_l2(states[u], states[a.to]), 1e-12);
    }
  EXPECT_EQ(arcs, expected);
  EXPECT_EQ(arc_count, arcs.size()) << "an arc twice";
  EXPECT_GT(expected.size(), 80u * 4u);  // some pairs are one-sided: the closure added arcs
}

// Each MPLB batch searches a subgraph of sPRM*'s valid roadmap on that
// batch's prefix (the same samples, the same rule), so MPLB never beats the
// best of those optima; it stays close to FMT* on the same samples, with
// fewer LP calls.
TEST(Mplb, NeverBeatsTheBatchesSprmOptimaAndTracksFmtStar) {
  const Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  double mplb_sum = 0.0, fmt_sum = 0.0;
  std::size_t mplb_lp = 0, fmt_lp = 0;
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    SCOPED_TRACE(seed);
    const PlannerOptions options = options_for(600, Connection::kRadius, seed);
    const PlanRun run = run_planner(Planner::kMplb, problem, options);
    const PlanRun fmt = run_planner(Planner::kFmt, problem, options);
    ASSERT_TRUE(run.result.solved);
    ASSERT_TRUE(fmt.result.solved);
    EXPECT_EQ(run.states, fmt.states);
    EXPECT_EQ(run.result.radius, fmt.result.radius);
    double best_sprm = kInf;
    for (std::size_t m : mplb_batch_sizes(options.samples)) {
      const PlanRun sprm = run_planner(Planner::kSprm, problem, options_for(m, Connection::kRadius, seed));
      if (sprm.result.solved) best_sprm = std::min(best_sprm, sprm.result.cost);
    }
    EXPECT_GE(run.result.cost, best_sprm - 1e-9);
    mplb_sum += run.result.cost;
    fmt_sum += fmt.result.cost;
    mplb_lp += run.lp_asked.size();
    fmt_lp += fmt.lp_asked.size();
  }
  EXPECT_LT(mplb_sum, 1.03 * fmt_sum);
  // The point of the bounds: all batches together ask fewer LP calls than
  // FMT*'s single run on all the samples.
  EXPECT_LT(mplb_lp, fmt_lp);
}

// ---- the expansion, step by step -----------------------------------------------

FmtGraph graph_of(std::size_t n, const std::vector<std::tuple<VertexId, VertexId, double>>& edges) {
  FmtGraph g;
  g.arcs.resize(n);
  for (const auto& [u, v, c] : edges) {
    g.arcs[u].push_back({v, c});
    g.arcs[v].push_back({u, c});
  }
  return g;
}

// The lazy rule: x is offered only its cheapest open parent; when that
// edge is invalid x waits (the valid second-best is not tried), and the
// invalid pair is never asked again.
TEST(FmtExpansion, LazyRuleTriesOnlyTheCheapestOpenParentAndCachesRejections) {
  // 0 start, 1 goal; 3 and 4 hang off the start; 2 is nearer to 4 than to 3.
  const FmtGraph g = graph_of(5, {{0, 3, 1.0}, {0, 4, 1.0}, {3, 2, 1.0}, {4, 2, 0.5}, {3, 1, 3.0}, {2, 1, 1.0}});
  std::vector<std::array<VertexId, 2>> asked;
  const auto connect = [&](VertexId y, VertexId x) {
    asked.push_back({y, x});
    return !(y == 4 && x == 2);
  };
  const FmtTree tree = fmt_expand(5, g, connect, FmtGuide{}, Deadline(0));
  // z=0 adds 3, 4; z=3 (ties by id) offers 2, then 1 (N(3)'s order): 2's
  // cheapest open parent is 4 (1.5 < 2), invalid, and 3 is not tried; 1
  // joins under 3; z=4: 2's cheapest open parent is 4 again: no new call.
  EXPECT_EQ(asked, (std::vector<std::array<VertexId, 2>>{{0, 3}, {0, 4}, {4, 2}, {3, 1}}));
  ASSERT_TRUE(tree.solved);
  EXPECT_DOUBLE_EQ(tree.cost[1], 4.0);
  EXPECT_EQ(tree.cost[2], kInf);
  EXPECT_EQ(tree.parent[1], 3u);
  EXPECT_EQ(tree.added, 3u);
  EXPECT_EQ(tree.expanded, 3u);  // 0, 3, 4; then the goal is popped
  EXPECT_EQ(tree.offers, 5u);    // (0,3) (0,4) (3,2) (3,1) (4,2): the bound on LP calls
  EXPECT_LE(asked.size(), tree.offers);
  EXPECT_EQ(fmt_tree_path(tree).vertices, (std::vector<VertexId>{0, 3, 1}));
}

// Vertices added while z is processed are not parents of z's other
// neighbours; and the goal is final once added.
TEST(FmtExpansion, NewVerticesOpenOnlyAfterTheirExpansionStep) {
  // From 0: 2 (cost 1) and 3 (cost 2.5); 3 would be cheaper via 2 (1 + 1) but
  // 2 is not open yet when 3 is connected, so 3 keeps its direct edge.
  const FmtGraph g = graph_of(4, {{0, 2, 1.0}, {0, 3, 2.5}, {2, 3, 1.0}, {3, 1, 1.0}});
  const FmtTree tree = fmt_expand(
      4, g, [](VertexId, VertexId) { return true; }, FmtGuide{}, Deadline(0));
  ASSERT_TRUE(tree.solved);
  EXPECT_DOUBLE_EQ(tree.cost[3], 2.5);
  EXPECT_EQ(tree.parent[3], 0u);
  EXPECT_DOUBLE_EQ(tree.cost[1], 3.5);
}

// The guide: infinite h and cost + h >= bound leave a vertex out with no LP
// call; A* order expands towards the goal first.
TEST(FmtExpansion, GuidePrunesWithoutLpAndOrdersByCostPlusH) {
  // A dead end 2 (h = inf) and a detour 3 next to the start; the goal via 4.
  const FmtGraph g = graph_of(5, {{0, 2, 0.1}, {0, 3, 0.2}, {0, 4, 1.0}, {4, 1, 1.0}, {3, 1, 5.0}});
  const std::vector<double> h = {2.0, 0.0, kInf, 5.0, 1.0};
  std::vector<std::array<VertexId, 2>> asked;
  const auto connect = [&](VertexId y, VertexId x) {
    asked.push_back({y, x});
    return true;
  };
  FmtTree tree = fmt_expand(5, g, connect, FmtGuide{h, kInf}, Deadline(0));
  ASSERT_TRUE(tree.solved);
  EXPECT_DOUBLE_EQ(tree.cost[1], 2.0);
  EXPECT_EQ(tree.cost[2], kInf);  // never asked: h = inf
  // z=0 adds 3 (key 5.2) and 4 (key 2); z=4 adds the goal (2), popped next:
  // 3 is never expanded.
  EXPECT_EQ(asked, (std::vector<std::array<VertexId, 2>>{{0, 3}, {0, 4}, {4, 1}}));
  EXPECT_EQ(tree.expanded, 2u);
  // With a bound of 5, 3 (0.2 + 5) is not even asked; with 2, nothing beats it.
  asked.clear();
  tree = fmt_expand(5, g, connect, FmtGuide{h, 5.0}, Deadline(0));
  EXPECT_TRUE(tree.solved);
  EXPECT_EQ(asked, (std::vector<std::array<VertexId, 2>>{{0, 4}, {4, 1}}));
  asked.clear();
  tree = fmt_expand(5, g, connect, FmtGuide{h, 2.0}, Deadline(0));
  EXPECT_FALSE(tree.solved);
  EXPECT_TRUE(asked.empty());
  EXPECT_FALSE(fmt_tree_path(tree).found());
}

// ---- cost, reproducibility, radius, limits -------------------------------------

// eta = 2 for R-NN as in test_planner_prm (the corner start's quarter ball
// is nearly empty at eta = 1 and small n).
TEST(Fmt, CostImprovesWithNOnAverage) {
  const Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  const double optimum = 2.0 * std::hypot(0.25, 0.75);
  for (Planner planner : {Planner::kFmt, Planner::kMplb})
    for (Connection connection : {Connection::kRadius, Connection::kKNearest}) {
      SCOPED_TRACE(std::string(planner_name(planner)).append(" ").append(connection_name(connection)));
      double previous = kInf;
      for (std::size_t n : {300, 1000, 3000}) {
        double sum = 0.0;
        const int seeds = 5;
        for (int seed = 1; seed <= seeds; ++seed) {
          PlannerOptions options = options_for(n, connection, seed);
          options.eta = 2.0;
          const PlanRun run = run_planner(planner, problem, options);
          ASSERT_TRUE(run.result.solved) << "n = " << n << " seed " << seed;
          EXPECT_GE(run.result.cost, optimum - 1e-9);
          sum += run.result.cost;
        }
        const double mean = sum / seeds;
        EXPECT_LE(mean, previous) << "n = " << n;
        previous = mean;
      }
      EXPECT_LT(previous, 1.06 * optimum);
    }
}

TEST(Fmt, SameSeedSamePathOtherSeedOtherPath) {
  const Problem problem = make_scenario("hypercube:d=4,mu=0.25");
  for (Planner planner : {Planner::kFmt, Planner::kMplb})
    for (Connection connection : {Connection::kRadius, Connection::kKNearest, Connection::kRadiusHeuristic}) {
      SCOPED_TRACE(std::string(planner_name(planner)).append(" ").append(connection_name(connection)));
      const PlanRun a = run_planner(planner, problem, options_for(600, connection, 9));
      const PlanRun b = run_planner(planner, problem, options_for(600, connection, 9));
      const PlanRun c = run_planner(planner, problem, options_for(600, connection, 10));
      ASSERT_TRUE(a.result.solved);
      EXPECT_EQ(a.result.path, b.result.path);
      EXPECT_EQ(a.result.cost, b.result.cost);
      EXPECT_EQ(a.lp_asked, b.lp_asked);
      EXPECT_NE(a.result.path, c.result.path);
      const PlanRun g = run_planner(planner, problem, options_for(600, connection, 9), "gnat");
      EXPECT_EQ(a.result.path, g.result.path);
    }
}

TEST(Fmt, RadiusIsTheVolumeModulesRn) {
  for (const char* spec : {"hypercube:d=4,mu=0.25", "grid3d:cells=1"}) {
    SCOPED_TRACE(spec);
    const Problem problem = make_scenario(spec);
    with_problem_space(problem, [&](const auto& space) {
      for (Planner planner : {Planner::kFmt, Planner::kMplb})
        for (double eta : {1.0, 2.0}) {
          PlannerOptions options = options_for(300, Connection::kRadius);
          options.eta = eta;
          const PlanRun plain = run_planner(planner, problem, options);
          const double n = static_cast<double>(plain.result.vertices);
          EXPECT_EQ(plain.result.vertices, plain.states.size());
          const ConnectionRadius r = connection_radius(space.atoms(), n, eta);
          EXPECT_EQ(plain.result.radius, r.r_n);
          options.connection = Connection::kRadiusHeuristic;
          const PlanRun heuristic = run_planner(planner, problem, options);
          // The projection only where it enlarges the ball (connection.hpp).
          EXPECT_EQ(heuristic.result.radius, r.heuristic_applies && r.heuristic_r_n > r.r_n ? r.heuristic_r_n : r.r_n);
          options.free_measure = 0.5 * space.measure();
          const PlanRun measured = run_planner(planner, problem, options);
          const ConnectionRadius rm = connection_radius(space.atoms(), n, eta, options.free_measure);
          EXPECT_EQ(measured.result.radius,
                    rm.heuristic_applies && rm.heuristic_r_n > rm.r_n ? rm.heuristic_r_n : rm.r_n);
        }
    });
  }
}

TEST(Fmt, InvalidStartOrGoalIsNotSolved) {
  for (Planner planner : {Planner::kFmt, Planner::kMplb})
    for (int end = 0; end < 2; ++end) {
      Problem problem = make_scenario("hypercube:d=2,mu=0.25");
      (end == 0 ? problem.start : problem.goal) = {0.5, 0.5};  // inside the obstacle
      const PlanRun run = run_planner(planner, problem, options_for(300, Connection::kRadius));
      EXPECT_FALSE(run.result.solved);
      EXPECT_TRUE(run.result.path.empty());
      EXPECT_EQ(run.result.cost, kInf);
      EXPECT_LE(run.cd_calls, 2u);
      EXPECT_TRUE(run.lp_asked.empty());
      EXPECT_TRUE(run.builds.empty());
    }
}

// Start and goal alone, the obstacle between them: the expansion empties
// its open set (FMT*), or G has no start-goal path / the edge is invalid (MPLB).
TEST(Fmt, DisconnectedIsNotSolved) {
  const Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  for (Planner planner : {Planner::kFmt, Planner::kMplb}) {
    const PlanRun run = run_planner(planner, problem, options_for(0, Connection::kRadius));
    EXPECT_FALSE(run.result.solved) << planner_name(planner);
    EXPECT_EQ(run.result.vertices, 2u);
    EXPECT_TRUE(run.result.path.empty());
  }
}

TEST(Fmt, TimeLimitStopsEarly) {
  const Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  for (Planner planner : {Planner::kFmt, Planner::kMplb}) {
    PlannerOptions options = options_for(50'000'000, Connection::kRadius);
    options.time_limit_s = 0.01;
    const auto t0 = std::chrono::steady_clock::now();
    const PlanRun run = run_planner(planner, problem, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(run.cd_calls, options.samples / 10);
    EXPECT_LT(seconds, 30.0);  // a hang guard (50M samples would take minutes), not a speed claim
  }
  // The expansion itself polls the deadline: a passed one stops it at once.
  const FmtGraph g = graph_of(3, {{0, 2, 1.0}, {2, 1, 1.0}});
  const Deadline passed(1e-9);
  while (!passed.passed()) {
  }
  const FmtTree tree = fmt_expand(
      3, g, [](VertexId, VertexId) { return true; }, FmtGuide{}, passed);
  EXPECT_FALSE(tree.solved);
  EXPECT_EQ(tree.expanded, 0u);
}

}  // namespace
}  // namespace nncd
