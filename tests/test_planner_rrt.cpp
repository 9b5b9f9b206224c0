// RRT* and LBT-RRT: they solve the paper's easy problems with every
// connection scheme, every returned path survives an independent fine check,
// runs are reproducible, costs only fall with more iterations, the radius is
// the volume module's (clamped to the range), and the primitives are called
// in the order each algorithm says (CD once per steered state, LP-A before
// the new vertex is inserted, LP-B after; graph work never around LP). The
// trees are checked against independent recomputations: RRT*'s costs and
// edges, LBT-RRT's lower bound (Dijkstra from scratch) and its invariant
// apx <= (1 + epsilon) lb.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "nncd/collision/checker.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/planner/lbt_rrt.hpp"
#include "nncd/planner/rrt_star.hpp"
#include "nncd/planner/tree.hpp"
#include "nncd/planner/tree_lower_bound.hpp"
#include "nncd/scenario/problem_space.hpp"
#include "nncd/scenario/scenario.hpp"
#include "nncd/volume/radius.hpp"
#include "planner_fixtures.hpp"

namespace nncd {

namespace {

using namespace testing_planners;

enum class Planner { kRrtStar, kLbtRrt };

const char* planner_name(Planner p) { return p == Planner::kRrtStar ? "rrt_star" : "lbt_rrt"; }
void PrintTo(Planner p, std::ostream* os) { *os << planner_name(p); }

// ---- recording the primitives --------------------------------------------

// One CD or LP call, in call order: the states (copies: a steered state is
// not in the store yet), the label, the answer, the store's size then, and
// whether a graph section (time_graph) was running.
struct Event {
  bool lp = false;
  MotionLabel label = MotionLabel::kPlain;
  std::vector<double> a, b;  // CD: a only
  bool answer = false;
  std::size_t store_size = 0;
  bool in_graph = false;
};

struct Recorder {
  const StateStore& store;
  std::vector<Event> events;
  bool in_graph = false;
  int graph_calls = 0;

  void add(bool lp, MotionLabel label, const double* a, const double* b, bool answer) {
    const auto n = static_cast<std::size_t>(store.state_size());
    Event e{lp, label, {a, a + n}, {}, answer, store.size(), in_graph};
    if (b != nullptr) e.b.assign(b, b + n);
    events.push_back(std::move(e));
  }
};

struct RecordingCd {
  Checker& inner;
  Recorder& rec;
  bool valid(const double* s) {
    const bool ok = inner.valid(s);
    rec.add(false, MotionLabel::kPlain, s, nullptr, ok);
    return ok;
  }
};

template <class Lp>
struct RecordingMotion {
  Lp& inner;
  Recorder& rec;
  bool valid_motion(const double* a, const double* b, MotionLabel label) {
    const bool ok = inner.valid_motion(a, b, label);
    rec.add(true, label, a, b, ok);
    return ok;
  }
};

// What the tests look at after a run: the result, the calls, the store, and
// the planner's structures (T / T_apx as parent + cost; G_lb's edges and lb).
struct TreeRun {
  PlannerResult result;
  std::vector<Event> events;
  int graph_calls = 0;
  std::vector<std::vector<double>> states;
  std::vector<TreeVertex> parent;
  std::vector<double> cost, edge_cost;
  TreeVertex goal_vertex = kNoTreeVertex;
  std::vector<std::tuple<TreeVertex, TreeVertex, double>> lb_edges;
  std::vector<double> lb;

  std::uint64_t count(bool lp, MotionLabel label = MotionLabel::kPlain) const {
    return static_cast<std::uint64_t>(std::count_if(
        events.begin(), events.end(), [&](const Event& e) { return e.lp == lp && (!lp || e.label == label); }));
  }
};

template <class P>
void copy_tree(const P& planner, const CostTree& tree, TreeRun& run) {
  for (TreeVertex v = 0; v < tree.size(); ++v) {
    run.parent.push_back(tree.parent(v));
    run.cost.push_back(tree.cost(v));
    run.edge_cost.push_back(tree.edge_cost(v));
  }
  run.goal_vertex = planner.growth().goal_vertex();
}

TreeRun run_planner(Planner planner, const Problem& problem, const PlannerOptions& options,
                    const std::string& backend = "kd_tree", bool detailed = true) {
  return with_problem_space(problem, [&](const auto& space) {
    CheckerOptions inflated;
    inflated.margin = safe_margin(problem, space, options);
    const auto checker = problem.make_checker({}, inflated);
    StateStore store(space.state_size());
    const auto nn = make_index(backend, space, store);
    Recorder rec{store, {}, false, 0};
    RecordingCd cd{*checker, rec};
    DiscreteMotionValidator motion(space, *checker, options.spacing);
    RecordingMotion<decltype(motion)> lp{motion, rec};
    const auto time_graph = [&](auto&& f) {
      ++rec.graph_calls;
      rec.in_graph = true;
      f();
      rec.in_graph = false;
    };
    TreeRun run;
    using CdT = decltype(cd);
    using LpT = decltype(lp);
    using SpaceT = std::decay_t<decltype(space)>;
    if (!detailed) {
      // The public entry points (the detail classes are what they run).
      run.result = planner == Planner::kRrtStar
                       ? rrt_star(space, problem.start, problem.goal, *nn, store, cd, lp, options, time_graph)
                       : lbt_rrt(space, problem.start, problem.goal, *nn, store, cd, lp, options, time_graph);
    } else if (planner == Planner::kRrtStar) {
      detail::RrtStar<SpaceT, CdT, LpT> p(space, problem.start, problem.goal, *nn, store, cd, lp, options);
      run.result = p.run(time_graph);
      copy_tree(p, p.tree(), run);
    } else {
      detail::LbtRrt<SpaceT, CdT, LpT> p(space, problem.start, problem.goal, *nn, store, cd, lp, options);
      run.result = p.run(time_graph);
      copy_tree(p, p.approximation(), run);
      const DynamicShortestPaths& g = p.lower_bound();
      for (TreeVertex u = 0; u < g.vertex_count(); ++u) {
        run.lb.push_back(g.distance(u));
        for (const auto& arc : g.out_arcs(u)) run.lb_edges.emplace_back(u, arc.to, arc.weight);
      }
    }
    run.events = std::move(rec.events);
    run.graph_calls = rec.graph_calls;
    for (std::size_t i = 0; i < store.size(); ++i)
      run.states.emplace_back(store[static_cast<Id>(i)], store[static_cast<Id>(i)] + store.state_size());
    return run;
  });
}

PlannerOptions tree_options(std::size_t iterations, Connection connection, std::uint64_t seed = 1) {
  PlannerOptions o = options_for(0, connection, seed);
  o.iterations = iterations;
  return o;
}

// ---- solving ---------------------------------------------------------------

struct Case {
  std::string scenario;
  std::size_t iterations;
  double resolution = 0.01;  // LP spacing, a fraction of the extent
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.scenario << " N=" << c.iterations << " res=" << c.resolution; }

class TreeSolves : public testing::TestWithParam<std::tuple<Planner, Connection, Case>> {};

TEST_P(TreeSolves, EasyProblemsWithAValidPath) {
  const auto [planner, connection, c] = GetParam();
  const Problem problem = make_scenario(c.scenario);
  PlannerOptions options = tree_options(c.iterations, connection);
  options.spacing = MotionSpacing::resolution(c.resolution);
  const TreeRun run = run_planner(planner, problem, options, "kd_tree", false);
  expect_valid_path(problem, options, run.result);
  EXPECT_EQ(run.result.vertices, run.states.size());
  EXPECT_EQ(run.result.edges, run.states.size() - 1);
  if (connection == Connection::kKNearest) {
    EXPECT_GT(run.result.k, 0u);
    EXPECT_EQ(run.result.radius, 0.0);
  } else {
    EXPECT_GT(run.result.radius, 0.0);
    EXPECT_EQ(run.result.k, 0u);
  }
  // The goal is a vertex, exactly once; CD: start, goal, one per steered state.
  EXPECT_EQ(std::count(run.states.begin(), run.states.end(), problem.goal), 1);
  EXPECT_LT(run.count(false), c.iterations + 3);
}

std::string case_name(const testing::TestParamInfo<TreeSolves::ParamType>& info) {
  const auto& [planner, connection, c] = info.param;
  std::string name = std::string(planner_name(planner))
                         .append("_")
                         .append(connection_name(connection))
                         .append("_")
                         .append(c.scenario)
                         .append("_N")
                         .append(std::to_string(c.iterations));
  return test_name(name);
}

const auto kPlanners = testing::Values(Planner::kRrtStar, Planner::kLbtRrt);
const auto kConnections = testing::Values(Connection::kRadius, Connection::kKNearest, Connection::kRadiusHeuristic);

INSTANTIATE_TEST_SUITE_P(Hypercube, TreeSolves,
                         testing::Combine(kPlanners, kConnections,
                                          testing::Values(Case{"hypercube:d=2,mu=0.25", 600},
                                                          Case{"hypercube:d=4,mu=0.25", 1000})),
                         case_name);

// Rigid bodies: cubicles at the PRM tests' LP spacing (0.2%, with its
// inflation margin). A tree needs far more iterations than a roadmap needs
// samples here (LP-A rejects most extensions through the walls): at seed 1
// the goal becomes vertex 277 of the 284 that 8000 iterations grow (seeds
// 2-11 do no better), the same vertex for every planner and connection (the
// tree's vertices depend only on the extensions). The
// Sec. 5.3 heuristic gives rnn's tree and path at this n, so it is not run
// again. grid3d is out of reach of a tree at test sizes (CD accepts ~0.5%
// of steered states; 30k iterations grow 65 vertices); TreeCalls and the
// radius test cover it.
INSTANTIATE_TEST_SUITE_P(Scenes, TreeSolves,
                         testing::Combine(kPlanners, testing::Values(Connection::kRadius, Connection::kKNearest),
                                          testing::Values(Case{"cubicles:robots=1", 8000, 0.002})),
                         case_name);

// One planar robot among ten random polygons (SE(2)): every scheme.
INSTANTIATE_TEST_SUITE_P(Polygons, TreeSolves,
                         testing::Combine(kPlanners, kConnections,
                                          testing::Values(Case{"random_polygons:robots=1,polygons=10", 3000, 0.002})),
                         case_name);

// ---- the order and number of primitive calls ---------------------------

std::map<std::vector<double>, Id> ids_of(const std::vector<std::vector<double>>& states) {
  std::map<std::vector<double>, Id> ids;
  for (Id i = 0; i < states.size(); ++i) ids.emplace(states[i], i);
  return ids;
}

// Replays the calls as iterations: LP-A from a tree state (within range) to
// a steered state s, which checks s first (kInMotion; with kSeparate, a CD
// call on s first and LP-A only when it is valid); if valid, s becomes the
// next vertex, after more LP-A to s from tree states (RRT*'s parent
// candidates; none for LBT-RRT) and before LP-B between tree states (RRT*:
// from s).
template <class S>
void expect_call_structure(const S& space, Planner planner, const TreeRun& run, double range, NewStateCheck check) {
  const auto& ev = run.events;
  ASSERT_GE(ev.size(), 2u);
  ASSERT_FALSE(ev[0].lp);
  ASSERT_FALSE(ev[1].lp);
  EXPECT_EQ(ev[0].a, run.states[0]);  // start, then goal
  const auto ids = ids_of(run.states);
  const auto stored_before = [&](const std::vector<double>& s, std::size_t size) {
    const auto it = ids.find(s);
    return it != ids.end() && it->second < size;
  };
  const bool separate = check == NewStateCheck::kSeparate;
  std::size_t pos = 2, steered = 0, added = 0;
  while (pos < ev.size()) {
    ++steered;
    if (separate) {
      const Event& cd = ev[pos++];
      ASSERT_FALSE(cd.lp) << "event " << pos - 1 << ": an iteration starts with CD";
      if (!cd.answer) continue;
      ASSERT_LT(pos, ev.size());
      ASSERT_EQ(ev[pos].b, cd.a) << "LP-A extends to the state CD checked";
    }
    const Event& ext = ev[pos++];
    ASSERT_TRUE(ext.lp && ext.label == MotionLabel::kA) << "event " << pos - 1 << ": an iteration's LP-A extends";
    const std::vector<double>& s = ext.b;
    ASSERT_TRUE(stored_before(ext.a, ext.store_size)) << "the extension starts at a tree vertex";
    EXPECT_FALSE(ext.in_graph);
    EXPECT_LE(space.distance(ext.a.data(), ext.b.data()), range * (1 + 1e-12)) << "steered beyond the range";
    if (!ext.answer) continue;
    const std::size_t id = ext.store_size;  // the id the new vertex gets
    ASSERT_LT(id, run.states.size());
    EXPECT_EQ(run.states[id], s) << "the extended state is the next vertex";
    ++added;
    // RRT*'s parent candidates, before the insertion: checked until the
    // first valid one. (The next iteration's extension comes after it.)
    std::set<std::vector<double>> rejected;
    for (; pos < ev.size() && ev[pos].lp && ev[pos].label == MotionLabel::kA && ev[pos].store_size == id; ++pos) {
      EXPECT_EQ(planner, Planner::kRrtStar) << "LBT-RRT has no LP-A but the extension";
      EXPECT_EQ(ev[pos].b, s);
      EXPECT_TRUE(stored_before(ev[pos].a, id));
      if (ev[pos].answer) {
        const bool last = pos + 1 == ev.size() || !ev[pos + 1].lp || ev[pos + 1].label != MotionLabel::kA ||
                          ev[pos + 1].store_size != id;
        EXPECT_TRUE(last) << "a parent candidate checked after a valid one";
      } else {
        rejected.insert(ev[pos].a);
      }
    }
    std::set<std::vector<double>> rewired;
    for (; pos < ev.size() && ev[pos].lp && ev[pos].label == MotionLabel::kB; ++pos) {
      const Event& e = ev[pos];
      EXPECT_EQ(e.store_size, id + 1) << "LP-B only after the vertex is in the tree";
      EXPECT_TRUE(stored_before(e.a, id + 1));
      EXPECT_TRUE(stored_before(e.b, id + 1));
      EXPECT_FALSE(e.in_graph) << "LP inside a graph section";
      if (planner == Planner::kRrtStar) {
        EXPECT_EQ(e.a, s) << "RRT* rewires from the new vertex";
        EXPECT_TRUE(rewired.insert(e.b).second) << "a neighbour rewired twice";
        EXPECT_FALSE(rejected.count(e.b)) << "LP-B on an edge LP-A found invalid (OMPL's validity cache)";
      }
    }
  }
  EXPECT_EQ(run.count(false), separate ? steered + 2 : 2) << "CD outside LP: start, goal (kSeparate: each steer)";
  EXPECT_EQ(added + 1, run.states.size());
}

// RRT*'s tree against recomputation: costs are sums of true distances along
// parents, every edge was found LP-valid, no cycles; one graph call per
// successful rewire.
template <class S>
void expect_rrt_star_tree(const S& space, const TreeRun& run) {
  const std::size_t n = run.states.size();
  ASSERT_EQ(run.parent.size(), n);
  std::set<std::pair<Id, Id>> valid;
  const auto ids = ids_of(run.states);
  for (const Event& e : run.events)
    if (e.lp && e.answer && ids.count(e.a) && ids.count(e.b)) {
      const Id a = ids.at(e.a), b = ids.at(e.b);
      valid.insert({std::min(a, b), std::max(a, b)});
    }
  EXPECT_EQ(run.parent[0], kNoTreeVertex);
  for (TreeVertex v = 1; v < n; ++v) {
    const TreeVertex p = run.parent[v];
    ASSERT_LT(p, n);
    const double d = space.distance(run.states[p].data(), run.states[v].data());
    EXPECT_NEAR(run.edge_cost[v], d, 1e-12 * std::max(1.0, d));
    EXPECT_NEAR(run.cost[v], run.cost[p] + run.edge_cost[v], 1e-12 * std::max(1.0, run.cost[v]));
    EXPECT_TRUE(valid.count({std::min(p, v), std::max(p, v)})) << "tree edge " << p << "-" << v << " never LP-valid";
    std::size_t steps = 0;
    for (TreeVertex u = v; u != 0 && steps <= n; u = run.parent[u]) ++steps;
    EXPECT_LE(steps, n) << "cycle through " << v;
  }
}

std::vector<double> dijkstra(std::size_t n, const std::vector<std::tuple<TreeVertex, TreeVertex, double>>& edges) {
  std::vector<std::vector<std::pair<TreeVertex, double>>> out(n);
  for (const auto& [u, v, w] : edges) out[u].push_back({v, w});
  std::vector<double> d(n, kInf);
  using Item = std::pair<double, TreeVertex>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  d[0] = 0.0;
  open.push({0.0, 0});
  while (!open.empty()) {
    const auto [du, u] = open.top();
    open.pop();
    if (du > d[u]) continue;
    for (const auto& [v, w] : out[u])
      if (du + w < d[v]) {
        d[v] = du + w;
        open.push({d[v], v});
      }
  }
  return d;
}

class TreeCalls : public testing::TestWithParam<std::tuple<Planner, Connection>> {};

TEST_P(TreeCalls, FollowTheAlgorithmAndTheTreesAreConsistent) {
  const auto [planner, connection] = GetParam();
  for (const char* spec : {"hypercube:d=4,mu=0.25", "grid3d:cells=1"})
    for (const NewStateCheck check : {NewStateCheck::kInMotion, NewStateCheck::kSeparate}) {
      SCOPED_TRACE(std::string(spec) + " " + new_state_check_name(check));
      const Problem problem = make_scenario(spec);
      PlannerOptions options = tree_options(800, connection, 3);
      options.new_state_check = check;
      const TreeRun run = run_planner(planner, problem, options);
      with_problem_space(problem, [&](const auto& space) {
        expect_call_structure(space, planner, run, tree_range(space, options), check);
        expect_rrt_star_tree(space, run);  // T_apx is such a tree too
      });
      // grid3d's corridors are too narrow for a tree of this size to cross
      // (CD accepts ~1% of steered states): its calls and trees are checked,
      // not its solution.
      const bool solvable = std::string(spec).starts_with("hypercube");
      if (solvable) {
        ASSERT_TRUE(run.result.solved);
        ASSERT_NE(run.goal_vertex, kNoTreeVertex);
        EXPECT_EQ(run.result.cost, run.cost[run.goal_vertex]);
      }
      const std::uint64_t valid_lp_b =
          static_cast<std::uint64_t>(std::count_if(run.events.begin(), run.events.end(), [](const Event& e) {
            return e.lp && e.label == MotionLabel::kB && e.answer;
          }));
      if (planner == Planner::kRrtStar) {
        EXPECT_EQ(static_cast<std::uint64_t>(run.graph_calls), valid_lp_b) << "one graph call per rewire";
        if (solvable) {
          EXPECT_GT(valid_lp_b, 0u);
        }
      } else {
        // G_lb: lb is the shortest path from scratch, lb <= apx <= (1 + eps) lb
        // everywhere, the goal's path included.
        const std::vector<double> lb = dijkstra(run.states.size(), run.lb_edges);
        ASSERT_EQ(run.lb.size(), lb.size());
        const double factor = 1.0 + options.epsilon;
        for (std::size_t v = 0; v < lb.size(); ++v) {
          EXPECT_NEAR(run.lb[v], lb[v], 1e-9 * std::max(1.0, lb[v])) << "vertex " << v;
          EXPECT_LE(run.lb[v], run.cost[v] * (1 + 1e-12));
          EXPECT_LE(run.cost[v], factor * run.lb[v] * (1 + 1e-12)) << "vertex " << v << " inconsistent";
        }
        EXPECT_GE(run.lb_edges.size(), run.states.size() - 1);
        if (solvable) {
          EXPECT_LE(run.result.cost, factor * run.lb[run.goal_vertex] * (1 + 1e-12));
          EXPECT_GT(run.count(true, MotionLabel::kB), 0u);
        }
      }
    }
}

INSTANTIATE_TEST_SUITE_P(All, TreeCalls, testing::Combine(kPlanners, kConnections),
                         [](const testing::TestParamInfo<TreeCalls::ParamType>& info) {
                           return std::string(planner_name(std::get<0>(info.param)))
                               .append("_")
                               .append(connection_name(std::get<1>(info.param)) == "rnn-heuristic"
                                           ? "rnn_heuristic"
                                           : connection_name(std::get<1>(info.param)));
                         });

// A tighter epsilon keeps the invariant with more LP-B (consistency) calls;
// epsilon = 0 makes T_apx a shortest-path tree of G_lb.
TEST(LbtRrt, EpsilonBoundsTheApproximation) {
  const Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  std::uint64_t previous_lp_b = 0;
  for (double epsilon : {2.0, 0.4, 0.0}) {
    SCOPED_TRACE(epsilon);
    PlannerOptions options = tree_options(800, Connection::kRadius, 4);
    options.epsilon = epsilon;
    const TreeRun run = run_planner(Planner::kLbtRrt, problem, options);
    ASSERT_TRUE(run.result.solved);
    for (std::size_t v = 0; v < run.lb.size(); ++v) EXPECT_LE(run.cost[v], (1 + epsilon) * run.lb[v] * (1 + 1e-12));
    const std::uint64_t lp_b = run.count(true, MotionLabel::kB);
    EXPECT_GE(lp_b, previous_lp_b);
    previous_lp_b = lp_b;
  }
  PlannerOptions bad = tree_options(10, Connection::kRadius);
  bad.epsilon = -0.1;
  EXPECT_THROW(run_planner(Planner::kLbtRrt, problem, bad), InputError);
}

// ---- reproducibility, anytime cost, radius, limits ----------------------

TEST(Tree, SameSeedSamePathOtherSeedOtherPath) {
  const Problem problem = make_scenario("hypercube:d=4,mu=0.25");
  for (Planner planner : {Planner::kRrtStar, Planner::kLbtRrt})
    for (Connection connection : {Connection::kRadius, Connection::kKNearest}) {
      SCOPED_TRACE(std::string(planner_name(planner)).append(" ").append(connection_name(connection)));
      const TreeRun a = run_planner(planner, problem, tree_options(600, connection, 9));
      const TreeRun b = run_planner(planner, problem, tree_options(600, connection, 9));
      const TreeRun c = run_planner(planner, problem, tree_options(600, connection, 10));
      ASSERT_TRUE(a.result.solved);
      EXPECT_EQ(a.result.path, b.result.path);
      EXPECT_EQ(a.result.cost, b.result.cost);
      EXPECT_EQ(a.states, b.states);
      EXPECT_EQ(a.events.size(), b.events.size());
      EXPECT_NE(a.result.path, c.result.path);
      // Another exact backend grows the same tree.
      const TreeRun g = run_planner(planner, problem, tree_options(600, connection, 9), "gnat");
      EXPECT_EQ(a.result.path, g.result.path);
      EXPECT_EQ(a.states, g.states);
    }
}

// Where the steered state is checked changes the calls, never the tree: CD
// and LP-A give the same answer on it.
TEST(Tree, NewStateCheckChangesCallsNotTheTree) {
  for (const Planner planner : {Planner::kRrtStar, Planner::kLbtRrt}) {
    SCOPED_TRACE(planner_name(planner));
    const Problem problem = make_scenario("hypercube:d=4,mu=0.25");
    PlannerOptions options = tree_options(600, Connection::kRadius, 5);
    options.new_state_check = NewStateCheck::kSeparate;
    const TreeRun separate = run_planner(planner, problem, options);
    options.new_state_check = NewStateCheck::kInMotion;
    const TreeRun in_motion = run_planner(planner, problem, options);
    ASSERT_TRUE(in_motion.result.solved);
    EXPECT_EQ(in_motion.states, separate.states);
    EXPECT_EQ(in_motion.parent, separate.parent);
    EXPECT_EQ(in_motion.result.path, separate.result.path);
    EXPECT_EQ(in_motion.result.cost, separate.result.cost);
    // In motion: no CD but start and goal outside LP; one LP-A more for
    // every steered state CD found invalid.
    const std::uint64_t steered = separate.count(false) - 2;
    EXPECT_EQ(in_motion.count(false), 2u);
    EXPECT_GT(steered, 0u);
    const std::uint64_t cd_invalid = static_cast<std::uint64_t>(std::count_if(
        separate.events.begin() + 2, separate.events.end(), [](const Event& e) { return !e.lp && !e.answer; }));
    EXPECT_EQ(in_motion.count(true, MotionLabel::kA), separate.count(true, MotionLabel::kA) + cd_invalid);
  }
  EXPECT_THROW(parse_new_state_check("before"), InputError);
  EXPECT_EQ(parse_new_state_check(new_state_check_name(NewStateCheck::kSeparate)), NewStateCheck::kSeparate);
}

// Robots bounded by their own sections (cubicles:sections=1, the paper's
// multi-robot set-up) keep to them in every vertex of the tree, and the tree
// grows where, bounded by the whole floor, each step sends every robot
// towards a random place anywhere on it and almost none succeeds.
TEST(Tree, EveryRobotStaysInItsOwnSection) {
  PlannerOptions options = tree_options(800, Connection::kRadius, 3);
  options.spacing = MotionSpacing::resolution(0.002);  // a margin that lets the start fit on the floor too
  const Problem own = make_cubicles({.robots = 3, .furniture = false, .sections = true});
  const Problem floor = make_cubicles({.robots = 3, .furniture = false, .sections = false});
  const TreeRun in_sections = run_planner(Planner::kRrtStar, own, options);
  const TreeRun on_floor = run_planner(Planner::kRrtStar, floor, options);
  std::size_t outside = 0;
  for (const std::vector<double>& q : in_sections.states)
    for (int i = 0; i < 3; ++i)
      for (std::size_t k = 0; k < 3; ++k) {
        const double x = q[7 * static_cast<std::size_t>(i) + k];
        outside += x < own.robot_box(i).lower[k] || x > own.robot_box(i).upper[k];
      }
  EXPECT_EQ(outside, 0u);
  EXPECT_GT(in_sections.states.size(), 10 * on_floor.states.size());
  // The floor's space does send robots out of their sections.
  with_problem_space(floor, [&](const auto& space) {
    Rng rng(5);
    std::vector<double> q(static_cast<std::size_t>(space.state_size()));
    int left = 0;
    for (int n = 0; n < 100; ++n) {
      space.sample(rng, q.data());
      left += q[0] > own.robot_box(0).upper[0] || q[1] > own.robot_box(0).upper[1];
    }
    EXPECT_GT(left, 50);
  });
}

TEST(Tree, IterationsDefaultToSamples) {
  const Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  for (Planner planner : {Planner::kRrtStar, Planner::kLbtRrt}) {
    PlannerOptions by_samples = options_for(400, Connection::kRadius, 2);
    const TreeRun a = run_planner(planner, problem, by_samples);
    PlannerOptions by_iterations = tree_options(400, Connection::kRadius, 2);
    by_iterations.samples = 7;
    const TreeRun b = run_planner(planner, problem, by_iterations);
    EXPECT_EQ(a.states, b.states);
    EXPECT_EQ(a.result.path, b.result.path);
    by_iterations.iterations = 300;
    EXPECT_NE(run_planner(planner, problem, by_iterations).states.size(), a.states.size());
  }
}

// The first 500 iterations of a 2000-iteration run are the 500-iteration run
// (rnn and knn do not depend on the total), so per seed the cost can only
// fall; on average it does, towards the optimum.
TEST(Tree, CostOnlyFallsWithIterations) {
  const Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  const double optimum = 2.0 * std::hypot(0.25, 0.75);  // around the cube's corner
  for (Planner planner : {Planner::kRrtStar, Planner::kLbtRrt})
    for (Connection connection : {Connection::kRadius, Connection::kKNearest}) {
      SCOPED_TRACE(std::string(planner_name(planner)).append(" ").append(connection_name(connection)));
      double sum_short = 0.0, sum_long = 0.0;
      int solved = 0;
      for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        const TreeRun early = run_planner(planner, problem, tree_options(500, connection, seed), "kd_tree", false);
        const TreeRun late = run_planner(planner, problem, tree_options(2000, connection, seed), "kd_tree", false);
        ASSERT_LE(early.states.size(), late.states.size());
        EXPECT_TRUE(std::equal(early.states.begin(), early.states.end(), late.states.begin())) << "seed " << seed;
        ASSERT_TRUE(late.result.solved) << "seed " << seed;
        EXPECT_GE(late.result.cost, optimum - 1e-9);
        if (!early.result.solved) continue;
        EXPECT_LE(late.result.cost, early.result.cost) << "seed " << seed;
        sum_short += early.result.cost;
        sum_long += late.result.cost;
        ++solved;
      }
      ASSERT_GE(solved, 3);
      // RRT* rewires towards the optimum; LBT-RRT only where the bound
      // 1 + epsilon breaks, so its cost may stay put.
      if (planner == Planner::kRrtStar)
        EXPECT_LT(sum_long, sum_short);
      else
        EXPECT_LE(sum_long, sum_short);
      EXPECT_LT(sum_long / solved, 1.25 * optimum);
    }
}

// The R-NN radius at the final tree size is min(r_n, range); with the
// heuristic, r_X1(n) in the projection decided at n_max = iterations + 1;
// K-NN's k is k_n. Ranges on both sides of r_n take both branches.
TEST(Tree, RadiusIsTheVolumeModulesRnClampedToTheRange) {
  int clamped = 0, unclamped = 0, projected = 0;
  for (const char* spec : {"hypercube:d=4,mu=0.25", "grid3d:cells=1", "random_polygons:robots=2"}) {
    SCOPED_TRACE(spec);
    const Problem problem = make_scenario(spec);
    with_problem_space(problem, [&](const auto& space) {
      for (Planner planner : {Planner::kRrtStar, Planner::kLbtRrt})
        for (double range : {0.0, 0.05 * space.extent(), space.extent()}) {
          SCOPED_TRACE(std::string(planner_name(planner)).append(" range ").append(std::to_string(range)));
          PlannerOptions options = tree_options(300, Connection::kRadius);
          options.range = range;
          const double step = tree_range(space, options);
          const TreeRun plain = run_planner(planner, problem, options, "kd_tree", false);
          const double n = static_cast<double>(plain.result.vertices);
          const double r_n = connection_radius(space.atoms(), n, options.eta).r_n;
          EXPECT_EQ(plain.result.radius, std::min(r_n, step));
          ++(r_n > step ? clamped : unclamped);

          options.connection = Connection::kRadiusHeuristic;
          const TreeRun heuristic = run_planner(planner, problem, options, "kd_tree", false);
          const double n_h = static_cast<double>(heuristic.result.vertices);
          // The schedule projects when the heuristic applies at n_max and
          // enlarges the radius there (connection.hpp).
          const ConnectionRadius at_max = connection_radius(space.atoms(), 301, options.eta);
          const bool projects = at_max.heuristic_applies && at_max.heuristic_r_n > at_max.r_n;
          if (projects) ++projected;
          const double r_h = projects ? radius_rn(at_max.effective_dimension, at_max.effective_measure,
                                                  at_max.effective_unit_ball_volume, options.eta, n_h)
                                      : connection_radius(space.atoms(), n_h, options.eta).r_n;
          EXPECT_EQ(heuristic.result.radius, std::min(r_h, step));

          options.connection = Connection::kKNearest;
          const TreeRun knn = run_planner(planner, problem, options, "kd_tree", false);
          EXPECT_EQ(knn.result.k,
                    static_cast<std::size_t>(k_n(space.dimension(), static_cast<double>(knn.result.vertices))));
          EXPECT_EQ(knn.result.radius, 0.0);
        }
    });
  }
  EXPECT_GT(clamped, 0);
  EXPECT_GT(unclamped, 0);
  // R^4 has one factor and on SE(3)^2 the projected radius would be below
  // r_n, so there the heuristic equals rnn; two robots in the 100-unit
  // polygon world (SE(2)^2) project onto R^2 x R^2 (2 planners x 3 ranges).
  EXPECT_EQ(projected, 6);
}

TEST(Tree, InvalidStartOrGoalIsNotSolved) {
  for (Planner planner : {Planner::kRrtStar, Planner::kLbtRrt}) {
    Problem problem = make_scenario("hypercube:d=2,mu=0.25");
    problem.goal = {0.5, 0.5};  // inside the obstacle
    const TreeRun bad_goal = run_planner(planner, problem, tree_options(200, Connection::kRadius));
    EXPECT_FALSE(bad_goal.result.solved);
    EXPECT_TRUE(bad_goal.result.path.empty());
    EXPECT_EQ(bad_goal.count(false), 2u);
    EXPECT_EQ(bad_goal.count(true, MotionLabel::kA) + bad_goal.count(true, MotionLabel::kB), 0u);
    EXPECT_TRUE(bad_goal.states.empty());
    problem = make_scenario("hypercube:d=2,mu=0.25");
    problem.start = {0.5, 0.5};
    const TreeRun bad_start = run_planner(planner, problem, tree_options(200, Connection::kRadius));
    EXPECT_FALSE(bad_start.result.solved);
    EXPECT_EQ(bad_start.count(false), 1u);
    EXPECT_TRUE(bad_start.states.empty());
  }
}

TEST(Tree, TimeLimitStopsEarly) {
  const Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  for (Planner planner : {Planner::kRrtStar, Planner::kLbtRrt}) {
    PlannerOptions options = tree_options(50'000'000, Connection::kRadius);
    options.time_limit_s = 0.02;
    const auto t0 = std::chrono::steady_clock::now();
    const TreeRun run = run_planner(planner, problem, options, "kd_tree", false);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(run.count(false), options.iterations / 100);
    EXPECT_GT(run.states.size(), 1u);
    EXPECT_EQ(run.result.vertices, run.states.size());
    EXPECT_LT(seconds, 30.0);  // a hang guard (50M iterations would take minutes), not a speed claim
  }
}

TEST(Tree, BadInputsThrow) {
  Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  problem.goal = {0.9};
  for (Planner planner : {Planner::kRrtStar, Planner::kLbtRrt})
    EXPECT_THROW(run_planner(planner, problem, tree_options(10, Connection::kRadius)), InputError);
}

// ---- the shared machinery ---------------------------------------------------

TEST(CostTree, ReparentPropagatesToTheWholeSubtree) {
  CostTree tree;
  tree.add_root();                              // 0
  const TreeVertex a = tree.add_child(0, 5.0);  // 1: 5
  const TreeVertex b = tree.add_child(a, 1.0);  // 2: 6
  const TreeVertex c = tree.add_child(b, 2.0);  // 3: 8
  const TreeVertex d = tree.add_child(a, 3.0);  // 4: 8
  const TreeVertex e = tree.add_child(0, 1.0);  // 5: 1
  tree.reparent(a, e, 1.0);                     // a: 2
  EXPECT_EQ(tree.cost(a), 2.0);
  EXPECT_EQ(tree.cost(b), 3.0);
  EXPECT_EQ(tree.cost(c), 5.0);
  EXPECT_EQ(tree.cost(d), 5.0);
  EXPECT_EQ(tree.children(0), (std::vector<TreeVertex>{e}));
  EXPECT_EQ(tree.children(e), (std::vector<TreeVertex>{a}));
  EXPECT_EQ(tree.path_to(c), (std::vector<TreeVertex>{0, e, a, b, c}));
}

// Against Dijkstra from scratch after every random insertion and removal;
// `affected` holds every vertex whose distance changed.
TEST(DynamicShortestPaths, AgreesWithDijkstraUnderInsertionsAndRemovals) {
  for (std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE(seed);
    Rng rng(seed);
    const std::size_t n = 60;
    DynamicShortestPaths g;
    for (std::size_t i = 0; i < n; ++i) g.add_vertex();
    std::vector<std::tuple<TreeVertex, TreeVertex, double>> edges;
    std::vector<TreeVertex> affected;
    std::vector<double> before(n, kInf);
    before[0] = 0.0;
    int removals = 0;
    for (int step = 0; step < 600; ++step) {
      const bool remove = !edges.empty() && rng.below(3) == 0;
      if (remove) {
        // Often a shortest-path edge, so that the repair runs.
        std::size_t k = rng.below(edges.size());
        for (std::size_t t = 0; t < edges.size() && rng.below(2) == 0; ++t) {
          const auto& [u, v, w] = edges[(k + t) % edges.size()];
          if (g.parent(v) == u) {
            k = (k + t) % edges.size();
            break;
          }
        }
        const auto [u, v, w] = edges[k];
        EXPECT_TRUE(g.remove_edge(u, v, affected));
        std::erase_if(edges, [&](const auto& e) { return std::get<0>(e) == u && std::get<1>(e) == v; });
        ++removals;
      } else {
        const auto u = static_cast<TreeVertex>(rng.below(n)), v = static_cast<TreeVertex>(rng.below(n));
        if (u == v) continue;
        const double w = 0.1 + rng.uniform01();
        g.add_edge(u, v, w, affected);
        edges.emplace_back(u, v, w);
      }
      const std::vector<double> expected = dijkstra(n, edges);
      const std::set<TreeVertex> reported(affected.begin(), affected.end());
      for (TreeVertex v = 0; v < n; ++v) {
        if (expected[v] == kInf)
          ASSERT_EQ(g.distance(v), kInf) << "step " << step << " vertex " << v;
        else
          ASSERT_NEAR(g.distance(v), expected[v], 1e-9) << "step " << step << " vertex " << v;
        if (g.distance(v) != before[v]) {
          EXPECT_TRUE(reported.count(v)) << "step " << step << " vertex " << v;
        }
        if (v != 0 && expected[v] < kInf) {
          const TreeVertex p = g.parent(v);
          ASSERT_LT(p, n);
          EXPECT_NEAR(g.distance(p) + g.parent_weight(v), g.distance(v), 1e-9);
        }
      }
      for (TreeVertex v = 0; v < n; ++v) before[v] = g.distance(v);
    }
    EXPECT_GT(removals, 100);
    EXPECT_EQ(g.edge_count(), edges.size());
    EXPECT_FALSE(g.remove_edge(0, 0, affected));
  }
}

}  // namespace
}  // namespace nncd
