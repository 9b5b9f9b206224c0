// sPRM* and Lazy-sPRM*: they solve the paper's easy problems with every
// connection scheme, every returned path survives an independent fine check,
// costs add up and improve with n, runs are reproducible, the radius is the
// volume module's, and the primitives are called as each algorithm says
// (sPRM*: CD once per sample, LP once per candidate edge; Lazy-sPRM*: LP only
// on edges of a current shortest path, and the same optimum).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <string>
#include <vector>

#include "nncd/collision/checker.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/local/inflation.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/planner/lazy_sprm_star.hpp"
#include "nncd/planner/lpa_star.hpp"
#include "nncd/planner/roadmap.hpp"
#include "nncd/planner/sprm_star.hpp"
#include "nncd/scenario/problem_space.hpp"
#include "nncd/scenario/scenario.hpp"
#include "nncd/space/euclidean.hpp"
#include "nncd/volume/radius.hpp"
#include "planner_fixtures.hpp"

namespace nncd {

namespace {

using namespace testing_planners;

enum class Planner { kSprm, kLazy };

const char* planner_name(Planner p) { return p == Planner::kSprm ? "sprm_star" : "lazy_sprm_star"; }

struct PlanRun {
  PlannerResult result;
  std::uint64_t cd_calls = 0;
  std::vector<std::array<Id, 2>> lp_asked;
  std::vector<bool> lp_answers;
  std::vector<std::vector<double>> states;  // the store after the run
  int graph_calls = 0;
};

PlanRun run_planner(Planner planner, const Problem& problem, const PlannerOptions& options,
                    const std::string& backend = "kd_tree") {
  return with_problem_space(problem, [&](const auto& space) {
    CheckerOptions inflated;
    inflated.margin = safe_margin(problem, space, options);
    const auto checker = problem.make_checker({}, inflated);
    StateStore store(space.state_size());
    const auto nn = make_index(backend, space, store);
    CountingChecker cd{*checker};
    DiscreteMotionValidator motion(space, *checker, options.spacing);
    RecordingLp<decltype(motion)> lp{motion, store, {}, {}};
    PlanRun run;
    const auto time_graph = [&](auto&& f) {
      ++run.graph_calls;
      f();
    };
    run.result = planner == Planner::kSprm
                     ? sprm_star(space, problem.start, problem.goal, *nn, store, cd, lp, options, time_graph)
                     : lazy_sprm_star(space, problem.start, problem.goal, *nn, store, cd, lp, options, time_graph);
    run.cd_calls = cd.calls;
    run.lp_asked = lp.asked;
    run.lp_answers = lp.answers;
    for (std::size_t i = 0; i < store.size(); ++i)
      run.states.emplace_back(store[static_cast<Id>(i)], store[static_cast<Id>(i)] + store.state_size());
    return run;
  });
}

struct Case {
  std::string scenario;
  std::size_t samples;
  double resolution = 0.01;  // LP spacing, a fraction of the extent
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.scenario << " n=" << c.samples << " res=" << c.resolution; }
void PrintTo(Planner p, std::ostream* os) { *os << planner_name(p); }

class PrmSolves : public testing::TestWithParam<std::tuple<Planner, Connection, Case>> {};

TEST_P(PrmSolves, EasyProblemsWithAValidPath) {
  const auto [planner, connection, c] = GetParam();
  const Problem problem = make_scenario(c.scenario);
  PlannerOptions options = options_for(c.samples, connection);
  options.spacing = MotionSpacing::resolution(c.resolution);
  const PlanRun run = run_planner(planner, problem, options);
  expect_valid_path(problem, options, run.result);
  EXPECT_EQ(run.result.vertices, run.states.size());
  if (connection == Connection::kKNearest) {
    EXPECT_GT(run.result.k, 0u);
    EXPECT_EQ(run.result.radius, 0.0);
  } else {
    EXPECT_GT(run.result.radius, 0.0);
    EXPECT_EQ(run.result.k, 0u);
  }
}

std::string case_name(const testing::TestParamInfo<PrmSolves::ParamType>& info) {
  const auto& [planner, connection, c] = info.param;
  std::string name = std::string(planner_name(planner)) + "_" + connection_name(connection) + "_" + c.scenario + "_n" +
                     std::to_string(c.samples);
  return test_name(name);
}

INSTANTIATE_TEST_SUITE_P(
    Hypercube, PrmSolves,
    testing::Combine(testing::Values(Planner::kSprm, Planner::kLazy),
                     testing::Values(Connection::kRadius, Connection::kKNearest, Connection::kRadiusHeuristic),
                     testing::Values(Case{"hypercube:d=2,mu=0.25", 300}, Case{"hypercube:d=4,mu=0.25", 1000},
                                     Case{"hypercube:d=8,mu=0.25", 2000})),
    case_name);

// Rigid bodies: the LP-safe inflation (Sec. 4.4) at OMPL's 1% resolution
// leaves too little free space for a small roadmap in cubicles, hence 0.2%
// there. On SE(3) the Sec. 5.3 radius (of R^3 alone) is below r_n and leaves
// these small roadmaps disconnected, so the heuristic is not asked to solve.
INSTANTIATE_TEST_SUITE_P(
    Scenes, PrmSolves,
    testing::Combine(testing::Values(Planner::kSprm, Planner::kLazy),
                     testing::Values(Connection::kRadius, Connection::kKNearest, Connection::kRadiusHeuristic),
                     testing::Values(Case{"cubicles:robots=1", 1000, 0.002}, Case{"grid3d:cells=1", 4000, 0.01})),
    case_name);

// One planar robot among ten random polygons (SE(2), the paper's Fig. 2b
// family with one robot): every connection scheme.
INSTANTIATE_TEST_SUITE_P(Polygons, PrmSolves,
                         testing::Combine(testing::Values(Planner::kSprm, Planner::kLazy),
                                          testing::Values(Connection::kRadius, Connection::kKNearest,
                                                          Connection::kRadiusHeuristic),
                                          testing::Values(Case{"random_polygons:robots=1,polygons=10", 1000, 0.002})),
                         case_name);

// ---- counts --------------------------------------------------------------

double dist_l2(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

// Every pair of vertices at distance <= r, brute force (R^d only).
std::set<std::array<Id, 2>> brute_force_edges(const std::vector<std::vector<double>>& states, double r) {
  std::set<std::array<Id, 2>> out;
  for (Id i = 0; i < states.size(); ++i)
    for (Id j = i + 1; j < states.size(); ++j)
      if (dist_l2(states[i], states[j]) <= r) out.insert({i, j});
  return out;
}

TEST(SprmStar, CallsCdOncePerSampleAndLpOncePerCandidateEdge) {
  const Problem problem = make_scenario("hypercube:d=4,mu=0.25");
  const PlannerOptions options = options_for(800, Connection::kRadius, 3);
  const PlanRun run = run_planner(Planner::kSprm, problem, options);
  ASSERT_TRUE(run.result.solved);
  EXPECT_EQ(run.cd_calls, options.samples + 2);
  const std::set<std::array<Id, 2>> asked(run.lp_asked.begin(), run.lp_asked.end());
  EXPECT_EQ(asked.size(), run.lp_asked.size()) << "an edge was checked twice";
  EXPECT_EQ(asked, brute_force_edges(run.states, run.result.radius));
  for (const auto& e : run.lp_asked) EXPECT_LT(e[0], e[1]);
  EXPECT_EQ(run.result.edges, static_cast<std::size_t>(std::count(run.lp_answers.begin(), run.lp_answers.end(), true)));
  EXPECT_EQ(run.graph_calls, 1);
}

TEST(SprmStar, KNearestChecksTheSymmetricClosureOnce) {
  const Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  const PlannerOptions options = options_for(400, Connection::kKNearest, 2);
  const PlanRun run = run_planner(Planner::kSprm, problem, options);
  ASSERT_TRUE(run.result.solved);
  const std::size_t n = run.states.size();
  EXPECT_EQ(run.result.k, std::min<std::size_t>(static_cast<std::size_t>(k_n(2, static_cast<double>(n))), n - 1));
  std::set<std::array<Id, 2>> expected;
  for (Id i = 0; i < n; ++i) {
    std::vector<std::pair<double, Id>> by_distance;
    for (Id j = 0; j < n; ++j)
      if (j != i) by_distance.push_back({dist_l2(run.states[i], run.states[j]), j});
    std::sort(by_distance.begin(), by_distance.end());
    for (std::size_t m = 0; m < run.result.k; ++m) {
      const Id j = by_distance[m].second;
      expected.insert({std::min(i, j), std::max(i, j)});
    }
  }
  const std::set<std::array<Id, 2>> asked(run.lp_asked.begin(), run.lp_asked.end());
  EXPECT_EQ(asked.size(), run.lp_asked.size());
  EXPECT_EQ(asked, expected);
}

// Dijkstra distances from `source` over `edges` (brute-force weights).
std::vector<double> distances_from(Id source, std::size_t n, const std::map<std::array<Id, 2>, double>& edges) {
  std::vector<std::vector<std::pair<Id, double>>> adj(n);
  for (const auto& [e, c] : edges) {
    adj[e[0]].push_back({e[1], c});
    adj[e[1]].push_back({e[0], c});
  }
  std::vector<double> d(n, kInf);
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

// Replays Lazy-sPRM*'s LP calls against an independent search: each edge
// it checks lies on a shortest start-goal path of the roadmap minus the
// edges found invalid before it.
void expect_lp_only_on_shortest_paths(const PlanRun& run) {
  const auto rgg = brute_force_edges(run.states, run.result.radius);
  std::map<std::array<Id, 2>, double> live;
  for (const auto& e : rgg) live[e] = dist_l2(run.states[e[0]], run.states[e[1]]);
  const std::size_t n = run.states.size();
  std::vector<double> from_start = distances_from(0, n, live), from_goal = distances_from(1, n, live);
  for (std::size_t i = 0; i < run.lp_asked.size(); ++i) {
    const auto e = run.lp_asked[i];
    ASSERT_TRUE(live.count(e)) << "LP on a pair that is not a live roadmap edge";
    const double c = live.at(e);
    const double best = from_start[1];
    const double through = std::min(from_start[e[0]] + c + from_goal[e[1]], from_start[e[1]] + c + from_goal[e[0]]);
    EXPECT_NEAR(through, best, 1e-9) << "LP call " << i << " is off every shortest path";
    if (!run.lp_answers[i]) {
      live.erase(e);
      from_start = distances_from(0, n, live);
      from_goal = distances_from(1, n, live);
    }
  }
}

TEST(LazySprmStar, CallsLpOnlyOnShortestPathEdgesAndFindsSprmsOptimum) {
  for (const char* spec : {"hypercube:d=2,mu=0.25", "hypercube:d=4,mu=0.25"}) {
    SCOPED_TRACE(spec);
    const Problem problem = make_scenario(spec);
    const PlannerOptions options = options_for(700, Connection::kRadius, 5);
    const PlanRun eager = run_planner(Planner::kSprm, problem, options);
    const PlanRun lazy = run_planner(Planner::kLazy, problem, options);
    ASSERT_TRUE(eager.result.solved);
    ASSERT_TRUE(lazy.result.solved);
    // The same roadmap: vertices, radius, CD calls.
    EXPECT_EQ(lazy.states, eager.states);
    EXPECT_EQ(lazy.result.radius, eager.result.radius);
    EXPECT_EQ(lazy.cd_calls, options.samples + 2);
    // Every LP call distinct, on a shortest path at its time, far fewer.
    const std::set<std::array<Id, 2>> asked(lazy.lp_asked.begin(), lazy.lp_asked.end());
    EXPECT_EQ(asked.size(), lazy.lp_asked.size());
    expect_lp_only_on_shortest_paths(lazy);
    EXPECT_LT(lazy.lp_asked.size() * 10, eager.lp_asked.size());
    // Each edge of the final path was checked and found valid.
    for (std::size_t i = 0; i + 1 < lazy.result.path.size(); ++i) {
      const auto id = [&](const std::vector<double>& s) {
        return static_cast<Id>(std::find(lazy.states.begin(), lazy.states.end(), s) - lazy.states.begin());
      };
      const Id a = id(lazy.result.path[i]), b = id(lazy.result.path[i + 1]);
      const auto pos =
          std::find(lazy.lp_asked.begin(), lazy.lp_asked.end(), std::array<Id, 2>{std::min(a, b), std::max(a, b)});
      ASSERT_NE(pos, lazy.lp_asked.end());
      EXPECT_TRUE(lazy.lp_answers[pos - lazy.lp_asked.begin()]);
    }
    // Lazy's answers are sPRM*'s on the same edges, so its path is sPRM*'s optimum.
    EXPECT_NEAR(lazy.result.cost, eager.result.cost, 1e-9);
  }
}

// On a rigid-body scene too: identical roadmaps, identical LP answers on
// the edges both check, so the same optimum with a fraction of the LP calls.
TEST(LazySprmStar, FindsSprmsOptimumOnAScene) {
  const Problem problem = make_scenario("grid3d:cells=1");
  const PlannerOptions options = options_for(4000, Connection::kRadius, 1);
  const PlanRun eager = run_planner(Planner::kSprm, problem, options);
  const PlanRun lazy = run_planner(Planner::kLazy, problem, options);
  ASSERT_TRUE(eager.result.solved);
  ASSERT_TRUE(lazy.result.solved);
  EXPECT_EQ(lazy.states, eager.states);
  EXPECT_NEAR(lazy.result.cost, eager.result.cost, 1e-9 * eager.result.cost);
  EXPECT_LT(lazy.lp_asked.size() * 3, eager.lp_asked.size());
  const std::set<std::array<Id, 2>> eager_edges(eager.lp_asked.begin(), eager.lp_asked.end());
  for (const auto& e : lazy.lp_asked) EXPECT_TRUE(eager_edges.count(e));
}

// ---- cost, reproducibility, radius, limits -------------------------------

// eta = 1 leaves the corner start isolated now and then (its quarter ball
// of radius r_n holds ~3 samples), hence eta = 2 for R-NN here.
TEST(Prm, CostImprovesWithNOnAverage) {
  const Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  // Around the cube's corner (0.75, 0.25): 2 |(0.75, 0.25)|.
  const double optimum = 2.0 * std::hypot(0.25, 0.75);
  for (Planner planner : {Planner::kSprm, Planner::kLazy})
    for (Connection connection : {Connection::kRadius, Connection::kKNearest}) {
      SCOPED_TRACE(std::string(planner_name(planner)) + " " + connection_name(connection));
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
      EXPECT_LT(previous, 1.05 * optimum);
    }
}

// Two robots in the 100-unit random-polygons world: at this n, SO(2)
// saturates and R^2 x R^2 alone has the larger radius, so the heuristic
// projects (Sec. 5.3) and connects more than plain R-NN does.
TEST(Prm, HeuristicProjectsOntoTranslationsWhereThatEnlargesTheBall) {
  const Problem problem = make_scenario("random_polygons:robots=2");
  PlannerOptions options = options_for(2000, Connection::kRadius);
  options.spacing = MotionSpacing::resolution(0.002);  // a thin inflation margin
  const PlanRun plain = run_planner(Planner::kLazy, problem, options);
  options.connection = Connection::kRadiusHeuristic;
  const PlanRun heuristic = run_planner(Planner::kLazy, problem, options);
  with_problem_space(problem, [&](const auto& space) {
    const double n = static_cast<double>(heuristic.result.vertices);
    const ConnectionRadius r = connection_radius(space.atoms(), n, 1.0);
    ASSERT_TRUE(r.heuristic_applies);
    EXPECT_EQ(r.effective_space, "R2:1^2");
    EXPECT_EQ(plain.result.radius, r.r_n);
    EXPECT_EQ(heuristic.result.radius, r.heuristic_r_n);
    EXPECT_GT(heuristic.result.radius, plain.result.radius);
  });
  EXPECT_GT(heuristic.result.edges, plain.result.edges);
  expect_valid_path(problem, options, heuristic.result);
}

TEST(Prm, SameSeedSamePathOtherSeedOtherPath) {
  const Problem problem = make_scenario("hypercube:d=4,mu=0.25");
  for (Planner planner : {Planner::kSprm, Planner::kLazy})
    for (Connection connection : {Connection::kRadius, Connection::kKNearest}) {
      const PlanRun a = run_planner(planner, problem, options_for(600, connection, 9));
      const PlanRun b = run_planner(planner, problem, options_for(600, connection, 9));
      const PlanRun c = run_planner(planner, problem, options_for(600, connection, 10));
      ASSERT_TRUE(a.result.solved);
      EXPECT_EQ(a.result.path, b.result.path);
      EXPECT_EQ(a.result.cost, b.result.cost);
      EXPECT_EQ(a.lp_asked, b.lp_asked);
      EXPECT_NE(a.result.path, c.result.path);
      // Another exact backend builds the same roadmap and finds the same path.
      const PlanRun g = run_planner(planner, problem, options_for(600, connection, 9), "gnat");
      EXPECT_EQ(a.result.path, g.result.path);
    }
}

TEST(Prm, RadiusIsTheVolumeModulesRn) {
  for (const char* spec : {"hypercube:d=4,mu=0.25", "grid3d:cells=1"}) {
    SCOPED_TRACE(spec);
    const Problem problem = make_scenario(spec);
    with_problem_space(problem, [&](const auto& space) {
      for (double eta : {1.0, 2.0}) {
        PlannerOptions options = options_for(200, Connection::kRadius);
        options.eta = eta;
        const PlanRun plain = run_planner(Planner::kLazy, problem, options);
        const double n = static_cast<double>(plain.result.vertices);
        const ConnectionRadius r = connection_radius(space.atoms(), n, eta);
        EXPECT_EQ(plain.result.radius, r.r_n);
        options.connection = Connection::kRadiusHeuristic;
        const PlanRun heuristic = run_planner(Planner::kLazy, problem, options);
        EXPECT_EQ(heuristic.result.radius, r.heuristic_applies && r.heuristic_r_n > r.r_n ? r.heuristic_r_n : r.r_n);
        options.free_measure = 0.5 * space.measure();
        const PlanRun measured = run_planner(Planner::kSprm, problem, options);
        const ConnectionRadius rm = connection_radius(space.atoms(), n, eta, options.free_measure);
        EXPECT_EQ(measured.result.radius,
                  rm.heuristic_applies && rm.heuristic_r_n > rm.r_n ? rm.heuristic_r_n : rm.r_n);
      }
    });
  }
  // The hypercube is one factor: the heuristic never applies; on SE(3)^2 at
  // this n it does, so both branches were compared above.
  RealVector r4(4);
  EXPECT_FALSE(connection_radius(r4.atoms(), 200, 1.0).heuristic_applies);
  with_problem_space(make_scenario("grid3d:cells=1"), [](const auto& space) {
    EXPECT_TRUE(connection_radius(space.atoms(), 200, 1.0).heuristic_applies);
  });
}

TEST(Prm, InvalidStartOrGoalIsNotSolved) {
  Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  problem.goal = {0.5, 0.5};  // inside the obstacle
  for (Planner planner : {Planner::kSprm, Planner::kLazy}) {
    const PlanRun run = run_planner(planner, problem, options_for(300, Connection::kRadius));
    EXPECT_FALSE(run.result.solved);
    EXPECT_TRUE(run.result.path.empty());
    EXPECT_EQ(run.cd_calls, 2u);
    EXPECT_TRUE(run.lp_asked.empty());
  }
}

TEST(Prm, TimeLimitStopsSampling) {
  const Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  for (Planner planner : {Planner::kSprm, Planner::kLazy}) {
    PlannerOptions options = options_for(50'000'000, Connection::kRadius);
    options.time_limit_s = 0.01;
    const auto t0 = std::chrono::steady_clock::now();
    const PlanRun run = run_planner(planner, problem, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(run.cd_calls, options.samples / 10);
    EXPECT_EQ(run.result.vertices, run.states.size());
    // Sampling and connecting stop (the count above); indexing what was
    // sampled does not. The clock only guards against a run that ignores the
    // limit (50M samples would take minutes): a hang guard, not a speed
    // claim, loose enough for ASan on a loaded machine.
    EXPECT_LT(seconds, 30.0);
  }
}

TEST(PlannerOptions, ParsesConnections) {
  EXPECT_EQ(parse_connection("rnn"), Connection::kRadius);
  EXPECT_EQ(parse_connection("knn"), Connection::kKNearest);
  EXPECT_EQ(parse_connection("rnn-heuristic"), Connection::kRadiusHeuristic);
  EXPECT_THROW(parse_connection("RNN"), InputError);
  EXPECT_THROW(parse_connection(""), InputError);
  for (Connection c : {Connection::kRadius, Connection::kKNearest, Connection::kRadiusHeuristic})
    EXPECT_EQ(parse_connection(connection_name(c)), c);
}

// ---- the graph search ----------------------------------------------------

// LPA* after every removal agrees with A* / Dijkstra from scratch, and its
// path is a path of that cost; it expands far fewer vertices than repeated
// searches would.
TEST(LpaStar, AgreesWithSearchFromScratchUnderRemovals) {
  for (std::uint64_t seed : {4, 5, 6}) {
    SCOPED_TRACE(seed);
    Rng rng(seed);
    const std::size_t n = 400;
    std::vector<std::array<double, 2>> p(n);
    for (auto& q : p) q = {rng.uniform01(), rng.uniform01()};
    p[0] = {0.0, 0.0};
    p[1] = {1.0, 1.0};
    Roadmap graph(n);
    for (VertexId i = 0; i < n; ++i)
      for (VertexId j = i + 1; j < n; ++j) {
        const double d = std::hypot(p[i][0] - p[j][0], p[i][1] - p[j][1]);
        if (d < 0.12) graph.add_edge(i, j, d);
      }
    std::vector<double> h(n);
    for (VertexId v = 0; v < n; ++v) h[v] = std::hypot(p[v][0] - 1.0, p[v][1] - 1.0);
    LpaStar search(graph, 0, 1, h);
    int removals = 0;
    for (;;) {
      search.compute();
      const RoadmapPath fresh = shortest_path(graph, 0, 1, h);
      const RoadmapPath dijkstra = shortest_path(graph, 0, 1);
      const RoadmapPath lpa = search.path();
      ASSERT_EQ(lpa.found(), fresh.found()) << removals;
      if (!fresh.found()) break;
      EXPECT_NEAR(lpa.cost, fresh.cost, 1e-12);
      EXPECT_NEAR(dijkstra.cost, fresh.cost, 1e-12);
      double sum = 0.0;
      ASSERT_EQ(lpa.vertices.front(), 0u);
      ASSERT_EQ(lpa.vertices.back(), 1u);
      for (std::size_t i = 0; i < lpa.edges.size(); ++i) {
        const RoadmapEdge& e = graph.edge(lpa.edges[i]);
        ASSERT_TRUE(graph.alive(lpa.edges[i]));
        EXPECT_TRUE((e.u == lpa.vertices[i] && e.v == lpa.vertices[i + 1]) ||
                    (e.v == lpa.vertices[i] && e.u == lpa.vertices[i + 1]));
        sum += e.cost;
      }
      EXPECT_NEAR(sum, lpa.cost, 1e-12);
      // Remove one edge of the path (as Lazy-sPRM* does), or sometimes a random one.
      const EdgeId e = rng.below(3) == 0 ? static_cast<EdgeId>(rng.below(graph.edges_added()))
                                         : lpa.edges[rng.below(lpa.edges.size())];
      if (!graph.alive(e)) continue;
      graph.remove_edge(e);
      search.edge_removed(e);
      ++removals;
    }
    EXPECT_GT(removals, 20);
  }
}

TEST(Roadmap, RemovedEdgesAreSkipped) {
  Roadmap graph(3);
  const EdgeId direct = graph.add_edge(0, 2, 1.0);
  graph.add_edge(0, 1, 0.75);
  graph.add_edge(1, 2, 0.75);
  EXPECT_EQ(shortest_path(graph, 0, 2).vertices, (std::vector<VertexId>{0, 2}));
  graph.remove_edge(direct);
  EXPECT_EQ(graph.edge_count(), 2u);
  const RoadmapPath around = shortest_path(graph, 0, 2);
  EXPECT_EQ(around.vertices, (std::vector<VertexId>{0, 1, 2}));
  EXPECT_DOUBLE_EQ(around.cost, 1.5);
  EXPECT_THROW(graph.add_edge(1, 1, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace nncd
