// Batch planners' two ways to find R-NN neighbourhoods (planner/options.hpp,
// BatchNeighbors): one AP call (all_pairs_within) and one R-NN query per
// vertex must give the same run, call for call, on every exact
// backend; the profile counts the first as one AP per batch and no R-NN,
// the second as R-NN queries and no AP. Every batch planner of the registry
// is run, so a new one is covered by this file.

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include "nncd/nn/factory.hpp"
#include "nncd/planner/registry.hpp"
#include "nncd/profile/profiler.hpp"
#include "nncd/profile/timed_index.hpp"
#include "nncd/scenario/scenario.hpp"
#include "planner_fixtures.hpp"

namespace nncd {
namespace {

using namespace testing_planners;

struct BatchRun {
  PlannerResult result;
  std::vector<std::array<Id, 2>> lp_asked;  // every LP call, in order
  std::vector<bool> lp_answers;
  std::uint64_t ap = 0, rnn = 0, knn = 0;  // profiled NN calls
  std::size_t reported = 0;                // neighbours and pairs the backend returned
};

template <class Descriptor>
BatchRun run_batch(const Descriptor& planner, const Problem& problem, const PlannerOptions& options,
                   const std::string& backend) {
  return with_problem_space(problem, [&](const auto& space) {
    const auto checker = problem.make_checker();  // not inflated: paths need not be safe here, only equal
    StateStore store(space.state_size());
    const auto raw = make_index(backend, space, store);
    Profiler profiler(true);
    TimedIndex nn(*raw, profiler);
    CountingChecker cd{*checker};
    DiscreteMotionValidator motion(space, *checker, options.spacing);
    RecordingLp<decltype(motion)> lp{motion, store, {}, {}};
    profiler.start();
    BatchRun run;
    run.result = planner.run(space, problem.start, problem.goal, nn, store, cd, lp, options, [](auto&& f) { f(); });
    profiler.stop();
    run.lp_asked = lp.asked;
    run.lp_answers = lp.answers;
    const Profile& p = profiler.profile();
    run.ap = p.count(Primitive::kAllPairs);
    run.rnn = p.count(Primitive::kRNearest);
    run.knn = p.count(Primitive::kKNearest);
    run.reported = raw->stats().reported;
    return run;
  });
}

struct Case {
  const char* scenario;
  Connection connection;
  std::size_t samples;
};

// Hypercubes in 2 and 4 d, and two robots among polygons where the
// heuristic projects onto the translations (test_planner_prm.cpp), so the
// AP answer is filtered by the projection.
const std::vector<Case> kCases = {
    {"hypercube:d=2,mu=0.25", Connection::kRadius, 500},
    {"hypercube:d=4,mu=0.25", Connection::kRadius, 800},
    {"hypercube:d=4,mu=0.25", Connection::kRadiusHeuristic, 800},
    {"random_polygons:robots=2", Connection::kRadiusHeuristic, 2000},
    {"random_polygons:robots=2", Connection::kRadius, 2000},
    {"cubicles:robots=1", Connection::kRadius, 600},  // SE(3): the join compares canonical quaternions
};

// Every exact backend of the registry (random_grid may miss pairs, and
// differently per query and per join).
std::vector<std::string> exact_backends() {
  std::vector<std::string> out;
  for (const NnBackendEntry& e : nn_backends().entries())
    if (e.info.has("exact") && e.info.has("within") && e.info.has("all_pairs")) out.push_back(e.info.name);
  return out;
}

template <class F>
void for_each_batch_planner(F&& f) {
  std::apply([&](const auto&... planner) { ((planner.info().has("batch") ? f(planner) : void()), ...); },
             planner_descriptors());
}

TEST(BatchNeighbors, AllPairsAndPerVertexGiveTheSameRunOnEveryExactBackend) {
  int planners = 0;
  for_each_batch_planner([&](const auto& planner) {
    ++planners;
    for (const Case& c : kCases)
      for (const std::string& backend : exact_backends()) {
        SCOPED_TRACE(std::string(planner.name) + " " + c.scenario + " " + connection_name(c.connection) + " " +
                     backend);
        const Problem problem = make_scenario(c.scenario);
        PlannerOptions options = options_for(c.samples, c.connection, 2);
        options.neighborhoods = BatchNeighbors::kAllPairs;
        const BatchRun ap = run_batch(planner, problem, options, backend);
        options.neighborhoods = BatchNeighbors::kPerVertex;
        const BatchRun per_vertex = run_batch(planner, problem, options, backend);
        EXPECT_EQ(ap.result.solved, per_vertex.result.solved);
        EXPECT_EQ(ap.result.cost, per_vertex.result.cost);
        EXPECT_EQ(ap.result.path, per_vertex.result.path);
        EXPECT_EQ(ap.result.vertices, per_vertex.result.vertices);
        EXPECT_EQ(ap.result.edges, per_vertex.result.edges);
        EXPECT_EQ(ap.result.radius, per_vertex.result.radius);
        EXPECT_EQ(ap.lp_asked, per_vertex.lp_asked);
        EXPECT_EQ(ap.lp_answers, per_vertex.lp_answers);
        EXPECT_TRUE(!ap.lp_asked.empty() || ap.result.edges > 0) << "nothing to compare";
        // One AP per roadmap (MPLB: per batch), nothing else; per vertex: R-NN only.
        EXPECT_GE(ap.ap, 1u);
        EXPECT_EQ(ap.rnn, 0u);
        EXPECT_EQ(per_vertex.ap, 0u);
        EXPECT_GE(per_vertex.rnn, ap.ap);
        if (planner.name == std::string("mplb")) {
          EXPECT_EQ(ap.ap, mplb_batch_sizes(options.samples).size());
        } else {
          EXPECT_EQ(ap.ap, 1u);
        }
        if (planner.name == std::string("sprm_star") || planner.name == std::string("lazy_sprm_star")) {
          EXPECT_EQ(per_vertex.rnn, per_vertex.result.vertices);  // every vertex asked once
          // A backend with a join of its own reports a pair once, not from
          // both ends (the others answer AP with a query per vertex).
          const ComponentInfo& info = nn_backends().at(backend).info;
          if (info.has("self_join") || info.has("scan")) {
            EXPECT_LT(ap.reported, per_vertex.reported);
          }
        }
      }
  });
  EXPECT_EQ(planners, 4);  // sPRM*, Lazy-sPRM*, FMT*, MPLB
}

// K-NN has no batch form: the option changes nothing and no AP is made.
TEST(BatchNeighbors, KNearestIsAlwaysPerVertex) {
  for_each_batch_planner([&](const auto& planner) {
    SCOPED_TRACE(planner.name);
    const Problem problem = make_scenario("hypercube:d=4,mu=0.25");
    PlannerOptions options = options_for(600, Connection::kKNearest, 3);
    options.neighborhoods = BatchNeighbors::kAllPairs;
    const BatchRun a = run_batch(planner, problem, options, "kd_tree");
    options.neighborhoods = BatchNeighbors::kPerVertex;
    const BatchRun b = run_batch(planner, problem, options, "kd_tree");
    EXPECT_EQ(a.ap, 0u);
    EXPECT_EQ(b.ap, 0u);
    EXPECT_GT(a.knn, 0u);
    EXPECT_EQ(a.knn, b.knn);
    EXPECT_EQ(a.result.path, b.result.path);
    EXPECT_EQ(a.lp_asked, b.lp_asked);
  });
}

// The AP pairs are exactly the oracle's pairs within the rule, in the
// per-vertex order (u, then distance, then v), projected under the heuristic.
TEST(BatchNeighbors, BatchPairsAreTheOraclesPairsInQueryOrder) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(std::string(c.scenario) + " " + connection_name(c.connection));
    const Problem problem = make_scenario(c.scenario);
    with_problem_space(problem, [&](const auto& space) {
      StateStore store(space.state_size());
      Rng rng(5);
      std::vector<double> s(static_cast<std::size_t>(space.state_size()));
      for (int i = 0; i < 400; ++i) {
        space.sample(rng, s.data());
        store.add(s.data());
      }
      const BatchVertices vertices{true, 0, store.size()};
      PlannerOptions options = options_for(400, c.connection);
      const ConnectionSchedule schedule(space, options, vertices.count);
      ConnectionRule rule = batch_rule(schedule, vertices.count);
      const double dropped = rule.query_radius - rule.radius;  // D2 under the projection, else 0
      rule.radius *= 3;                                        // enough pairs to test at this n
      rule.query_radius = rule.radius + dropped;
      const auto kd = make_index("kd_tree", space, store);
      index_batch_vertices(*kd, vertices, rule);
      const std::vector<BatchPair> pairs = batch_pairs(*kd, vertices, rule);
      std::vector<BatchPair> expected;
      for (VertexId u = 0; u < vertices.count; ++u) {
        std::vector<BatchPair> row;
        for (VertexId v = u + 1; v < vertices.count; ++v) {
          const double d = space.distance(store[u], store[v]);
          const bool near = rule.projection != nullptr ? rule.projection->distance(store[u], store[v]) <= rule.radius
                                                       : d <= rule.radius;
          if (near) row.push_back({u, v, d});
        }
        std::sort(row.begin(), row.end(), [](const BatchPair& a, const BatchPair& b) {
          return a.cost != b.cost ? a.cost < b.cost : a.v < b.v;
        });
        expected.insert(expected.end(), row.begin(), row.end());
      }
      ASSERT_EQ(pairs.size(), expected.size());
      EXPECT_GT(pairs.size(), 400u);
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        ASSERT_EQ(pairs[i].u, expected[i].u) << i;
        ASSERT_EQ(pairs[i].v, expected[i].v) << i;
        ASSERT_NEAR(pairs[i].cost, expected[i].cost, 1e-12) << i;
      }
    });
  }
}

TEST(BatchNeighbors, ParsesAndNames) {
  EXPECT_EQ(parse_batch_neighbors("all-pairs"), BatchNeighbors::kAllPairs);
  for (BatchNeighbors how : {BatchNeighbors::kAuto, BatchNeighbors::kAllPairs, BatchNeighbors::kPerVertex})
    EXPECT_EQ(parse_batch_neighbors(batch_neighbors_name(how)), how);
  EXPECT_THROW(parse_batch_neighbors("ap"), InputError);
  EXPECT_EQ(PlannerOptions{}.neighborhoods, BatchNeighbors::kAuto);
  EXPECT_EQ(resolved_neighbors(BatchNeighbors::kAuto, false), BatchNeighbors::kAllPairs);
  EXPECT_EQ(resolved_neighbors(BatchNeighbors::kAuto, true), BatchNeighbors::kPerVertex);
  EXPECT_EQ(resolved_neighbors(BatchNeighbors::kAllPairs, true), BatchNeighbors::kAllPairs);
}

// The default (auto) is the planner's own way: one AP call for those that
// need every neighbourhood, queries on demand for those that say so (FMT*).
TEST(BatchNeighbors, AutoIsAllPairsUnlessThePlannerAsksOnDemand) {
  int on_demand = 0;
  for_each_batch_planner([&](const auto& planner) {
    SCOPED_TRACE(planner.name);
    const Problem problem = make_scenario("hypercube:d=4,mu=0.25");
    const PlannerOptions options = options_for(600, Connection::kRadius, 3);
    ASSERT_EQ(options.neighborhoods, BatchNeighbors::kAuto);
    const BatchRun run = run_batch(planner, problem, options, "kd_tree");
    if (planner.info().has("nn_on_demand")) {
      ++on_demand;
      EXPECT_EQ(run.ap, 0u);
      EXPECT_GT(run.rnn, 0u);
    } else {
      EXPECT_GE(run.ap, 1u);
      EXPECT_EQ(run.rnn, 0u);
    }
  });
  EXPECT_EQ(on_demand, 1);  // FMT*
}

}  // namespace
}  // namespace nncd
