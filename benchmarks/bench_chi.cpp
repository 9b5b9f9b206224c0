// chi = T_NN / T_CD of whole planner runs (paper Secs. 4-5), nncd's planners
// and OMPL's as peers, every primitive timed by the same Profiler.
//
//   Chi/<planner>/<scenario spec>/n:<n>        an nncd planner
//   Chi/ompl_<Planner>/<scenario spec>/n:<n>   an OMPL 1.5.2 planner
//
// Pairs (variant / peer, for tools/bench_ratios.py --peer P --variants V):
// sprm_star / ompl_PRMstar, lazy_sprm_star / ompl_LazyPRMstar, rrt_star /
// ompl_RRTstar, lbt_rrt / ompl_LBTRRT, fmt_star / ompl_FMT; mplb has no
// OMPL peer. And OMPL against OMPL on nncd's backend: ompl_PRMstar_nncd /
// ompl_PRMstar and ompl_RRTstar_nncd / ompl_RRTstar, the same planner, budget
// and problem with its default GNAT swapped for nncd's default backend (auto) by
// nncd::use_nncd_nearest_neighbors (docs/PERFORMANCE.md); on the mesh
// problems, ompl_RRTstar_nncd_cd / ompl_RRTstar, the same with FCL swapped
// for nncd's checker. And each batch planner against itself the other way
// (planner/options.hpp, BatchNeighbors): <planner> / <planner>_per_vertex,
// n R-NN queries instead of the default one AP call, and fmt_star /
// fmt_star_all_pairs, the one AP call instead of its default queries on
// demand (compare nn_total_s: tools/bench_ratios.py --metric nn_total_s).
// n is the number of samples (batch planners) or iterations
// (RRT*, LBT-RRT); sizes 1000 (in ci/test's bench-smoke) and 10000 (the
// measured size, left out of the smoke by its /n:<d>0000 rule). Scenarios:
// the paper's hypercube (d = 4, 8), cubicles (SE(3), SE(3)^2), grid3d
// (MPLB's, nncd only) and, for RRT*, the open rooms at OMPL.app's scale with
// two and three robots, where NN is most of the run. Every nncd planner: R-NN (Eq. 1, eta = 1), the
// default index (auto), the problem's default checker, seed 1.
//
// One iteration is one whole planner run on a fresh store, index, profiler
// (nncd) or a fresh SpaceInformation, problem definition and planner (OMPL);
// the problem, its checker, the probe states and the budget are built once
// per scenario and cached. The time reported is the planner call's wall time
// (timing is paused around the setup, the profiler's batch-timing passes and
// the counters), so it is the run's Profile::total_seconds. Runs repeat to
// Google Benchmark's min_time (0.5 s by default; a size-10000 run is
// usually one iteration).
//
// Counters (per run): nn_s cd_s lp_s graph_s other_s (seconds, as in
// profile.hpp), chi, solved (0/1), cost (path length, 0 when not solved),
// vertices, and the counts n_nn n_knn n_rnn n_cd n_lp n_lp_a n_lp_b
// n_cd_in_lp dist_evals. An nncd planner that does not solve a problem of
// kMustSolve skips its run with an error: a broken planner must not post
// a fast time.
//
// Fairness: what is the same on both sides
//  * the problem: start, goal, bounds, and the C-space with OMPL's default
//    weights (nncd's spaces are defined to match; checked: the OMPL space's
//    maximum extent must equal nncd's, or the run is skipped);
//  * LP: discrete checking at resolution 0.01 of that extent, check the end
//    state, then breadth-first bisection (OMPL's DiscreteMotionValidator on
//    one side, nncd's, which reimplements it, on the other);
//  * how time is taken: one Profiler class, TimedChecker for CD (so the
//    same call-by-call / batch decision on the same probe states), LP timed
//    with its CD calls attributed to CD and CD-in-LP, NN upkeep (inserts,
//    builds, removals) timed as NN; conversions of OMPL states into nncd's
//    layout happen outside the CD clock;
//  * the budget, as a roadmap size or an iteration count
//    (peers/ompl_planners.hpp): PRM* and FMT* sample valid states only, so
//    they get the number of vertices sPRM* builds from n samples, not n.
// What differs, on purpose (each side as its users run it):
//  * CD on mesh scenes: nncd's FCL checker against FCL called the way
//    OMPL.app calls it (peers/omplapp_fcl.hpp); the hypercube uses nncd's
//    analytic checker on both sides (the same data, the same code);
//  * NN: nncd's default backend (auto) against OMPL's default, GNAT (what SelfConfig picks;
//    the *_nncd peers run OMPL's planner on nncd's);
//  * connection: nncd's R-NN with Eq. 1's radius; OMPL's PRM*, LazyPRM*,
//    RRT*, LBT-RRT and FMT* use their default k-nearest rules;
//  * graph search is timed (graph_s) on the nncd side only: OMPL's planners
//    search inside their own code, so theirs is in other_s;
//  * the algorithms themselves (batch sPRM* vs OMPL's incremental PRM*,
//    which also runs a solution-checking thread next to the roadmap; its
//    `solved` is what that thread, polling every 1 ms, saw last, so on a
//    loaded machine a roadmap that connects start and goal may still report
//    unsolved).
// Reproducibility: nncd runs are deterministic (fixed seed; their counts are
// in ci/bench-compare). OMPL draws from one process-wide RNG seeded once
// here (ompl::RNG::setSeed before any RNG exists), so an OMPL run's counts
// depend on which benchmarks ran before it, and PRM's timed alternation of
// growing and expanding makes them timing-dependent too: they are never
// baseline counters.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "bench_problems.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/ompl/problem.hpp"
#include "nncd/planner/registry.hpp"
#include "nncd/profile/record.hpp"
#include "nncd/profile/timed_checker.hpp"
#include "nncd/profile/timed_index.hpp"
#include "nncd/profile/timed_motion.hpp"
#include "nncd/scenario/problem_space.hpp"
#include "peers/ompl_planners.hpp"
#include "peers/omplapp_fcl.hpp"

namespace nncd::bench {
namespace {

constexpr std::uint64_t kSeed = 1;
constexpr std::size_t kProbeStates = 256;
constexpr double kResolution = 0.01;
const std::vector<std::size_t> kSizes = {1000, 10000};

// nncd's planners: every entry of the planner registry (planner/registry.hpp),
// each a descriptor with a name and run(...), the common signature.
const auto kNncdPlanners = planner_descriptors();

// Scenarios of the nncd planners, and those the OMPL peers run on too.
const std::vector<std::string> kScenarios = {"hypercube:d=4,mu=0.25", "hypercube:d=8,mu=0.25", "cubicles:robots=1",
                                             "cubicles:robots=2", "grid3d:cells=2"};
const std::vector<std::string> kPeerScenarios = {"hypercube:d=4,mu=0.25", "hypercube:d=8,mu=0.25", "cubicles:robots=1",
                                                 "cubicles:robots=2"};
// Mesh problems of the character users bring (data/README.md): RRT* only,
// nncd's against OMPL's, each on its own CD (nncd's FCL checker; FCL as
// OMPL.app calls it), and OMPL's on nncd's checker (ompl_RRTstar_nncd_cd); the
// user's own .cfg files (NNCD_BENCH_PROBLEMS, bench_problems.hpp) join them.
const std::vector<std::string> kMeshScenarios = {"cfg:puzzle", "cfg:apartment", "cfg:spiral", "cfg:bug_trap"};
// Where NN is most of RRT*'s run: the open rooms of Figs. 4-5 at OMPL.app's
// scale, each robot in its own section (trees that keep growing), two and
// three rigid bodies (SE(3)^2, SE(3)^3). RRT* only: nncd's, OMPL's on its
// GNAT and OMPL's on nncd's default backend (ompl_RRTstar_nncd).
const std::vector<std::string> kOpenRoomScenarios = {"cubicles:scale=25,sections=1,furniture=0,robots=2",
                                                     "cubicles:scale=25,sections=1,furniture=0,robots=3"};
// Problems every nncd planner must solve at every size (the guard).
const std::vector<std::string> kMustSolve = {"hypercube:d=4,mu=0.25", "hypercube:d=8,mu=0.25"};

// A scenario as both sides run it, built once.
struct ChiWorkload {
  Problem problem;
  std::unique_ptr<Checker> checker;       // nncd's: FCL on meshes, analytic on the hypercube
  std::unique_ptr<Checker> peer_checker;  // OMPL's: OMPL.app-style FCL on meshes, the same analytic one otherwise
  std::vector<double> probes;             // kProbeStates states for TimedChecker's batch decision
  double extent = 0.0;
  std::map<std::size_t, std::size_t> vertices;  // n -> sPRM*'s vertex count (valid samples + 2)
};

ChiWorkload& chi_workload(const std::string& spec) {
  static std::map<std::string, std::unique_ptr<ChiWorkload>> cache;
  auto& slot = cache[spec];
  if (slot) return *slot;
  auto w = std::make_unique<ChiWorkload>();
  w->problem = load_problem(spec);
  w->checker = w->problem.make_checker();
  if (w->problem.scene) w->peer_checker = std::make_unique<peers::OmplAppFclChecker>(*w->problem.scene);
  with_problem_space(w->problem, [&](const auto& space) {
    const auto size = static_cast<std::size_t>(space.state_size());
    Rng rng(kSeed ^ 0x9e3779b97f4a7c15ULL);  // as `nncd plan` probes
    w->probes.resize(kProbeStates * size);
    for (std::size_t i = 0; i < kProbeStates; ++i) space.sample(rng, w->probes.data() + i * size);
    w->extent = space.extent();
  });
  slot = std::move(w);
  return *slot;
}

Checker& peer_checker(ChiWorkload& w) { return w.peer_checker ? *w.peer_checker : *w.checker; }

// sPRM*'s vertex count from n samples: start, goal and the valid samples
// among the n it draws (the same Rng, the same draws; batch_roadmap.hpp).
std::size_t batch_vertex_count(ChiWorkload& w, std::size_t n) {
  auto [it, inserted] = w.vertices.try_emplace(n, 0);
  if (!inserted) return it->second;
  with_problem_space(w.problem, [&](const auto& space) {
    Rng rng(kSeed);
    std::vector<double> sample(static_cast<std::size_t>(space.state_size()));
    std::size_t valid = 0;
    for (std::size_t i = 0; i < n; ++i) {
      space.sample(rng, sample.data());
      valid += w.checker->valid(sample.data());
    }
    it->second = valid + 2;
  });
  return it->second;
}

void report(benchmark::State& state, const peers::RunOutcome& out) {
  const Profile& p = out.profile;
  auto& c = state.counters;
  write_bench_counters(p, c);  // the run record's fields (profile/record.hpp): nn_total_s is T_NN
  c["solved"] = out.solved;
  c["cost"] = out.solved ? out.cost : 0.0;  // not infinity: JSON has no inf
  c["vertices"] = static_cast<double>(out.vertices);
}

PlannerOptions nncd_options(std::size_t n) {
  PlannerOptions options;
  options.samples = n;
  options.iterations = n;  // incremental planners; batch ones ignore it
  options.connection = Connection::kRadius;
  options.spacing = MotionSpacing::resolution(kResolution);
  options.seed = kSeed;
  return options;
}

// One profiled run of an nncd planner on a fresh store, index and profiler;
// `timer` runs only for the planner call.
template <class Planner, Space S>
peers::RunOutcome run_nncd_once(const Planner& planner, const S& space, ChiWorkload& w, const PlannerOptions& options,
                                benchmark::State& timer) {
  timer.PauseTiming();
  peers::RunOutcome out;  // the same summary as an OMPL run's
  {
    StateStore store(space.state_size());
    const std::unique_ptr<NearestNeighbors> raw = make_index(default_nn_backend(), space, store);
    Profiler profiler(true);
    TimedIndex nn(*raw, profiler);
    TimedChecker cd(*w.checker, profiler, w.probes);
    TimedMotionValidator lp(space, cd, options.spacing, profiler);
    auto time_graph = [&](auto&& body) { profiler.time(Primitive::kGraph, body); };
    timer.ResumeTiming();
    profiler.start();
    const PlannerResult result =
        planner.run(space, w.problem.start, w.problem.goal, nn, store, cd, lp, options, time_graph);
    timer.PauseTiming();
    profiler.stop();
    out.profile = profiler.profile();
    out.solved = result.solved;
    out.cost = result.solved ? result.cost : 0.0;
    out.vertices = result.vertices;
  }
  timer.ResumeTiming();
  return out;
}

template <class Planner>
void run_nncd(benchmark::State& state, const Planner& planner, const std::string& spec, std::size_t n,
              BatchNeighbors neighborhoods = PlannerOptions{}.neighborhoods) {
  ChiWorkload& w = chi_workload(spec);
  PlannerOptions options = nncd_options(n);
  options.neighborhoods = neighborhoods;
  const bool must_solve = std::find(kMustSolve.begin(), kMustSolve.end(), spec) != kMustSolve.end();
  with_problem_space(w.problem, [&](const auto& space) {
    for (auto _ : state) {
      const peers::RunOutcome out = run_nncd_once(planner, space, w, options, state);
      report(state, out);
      if (must_solve && !out.solved) {
        state.SkipWithError(std::string(planner.name).append(" did not solve ").append(spec).c_str());
        break;
      }
    }
  });
}

// `nncd_cd`: the OMPL planner checks states with nncd's checker instead of
// FCL as OMPL.app calls it (what nncd::use_nncd_collision_checker gives an
// OMPL user), everything else the same.
void run_peer(benchmark::State& state, const peers::OmplPeer& peer, const std::string& spec, std::size_t n,
              bool nncd_cd = false) {
  ChiWorkload& w = chi_workload(spec);
  peers::OmplProblem problem{nncd::make_ompl_problem_space(w.problem), w.problem.start, w.problem.goal};
  const double extent = problem.space->getMaximumExtent();
  if (std::abs(extent - w.extent) > 1e-9 * w.extent)
    throw std::runtime_error(std::string("the OMPL space's extent ")
                                 .append(std::to_string(extent))
                                 .append(" is not nncd's ")
                                 .append(std::to_string(w.extent)));
  const peers::OmplBudget budget{n, batch_vertex_count(w, n)};
  for (auto _ : state) {
    const peers::RunOutcome out =
        peers::run_ompl_peer(peer, problem, nncd_cd ? *w.checker : peer_checker(w), w.probes, budget, state);
    report(state, out);
  }
}

void add_chi(const std::string& variant, const std::string& spec, std::size_t n, auto body) {
  add_guarded(std::string("Chi/").append(variant).append("/").append(spec).append("/n:").append(std::to_string(n)),
              std::move(body))
      ->Unit(benchmark::kMillisecond);
}

const bool registered = [] {
  // Before any OMPL RNG exists (static initialisation creates none).
  ompl::RNG::setSeed(kSeed);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  add_user_problem_errors("Chi");
  for (const std::size_t n : kSizes) {
    for (const std::string& spec : kScenarios)
      std::apply(
          [&](const auto&... planner) {
            (add_chi(planner.name, spec, n, [=](benchmark::State& s) { run_nncd(s, planner, spec, n); }), ...);
            // Batch planners the other way: n R-NN queries instead of one
            // AP call, or (a planner that asks on demand) the one AP call.
            (
                [&] {
                  if (!planner.info().has("batch")) return;
                  const bool on_demand = planner.info().has("nn_on_demand");
                  const BatchNeighbors other = on_demand ? BatchNeighbors::kAllPairs : BatchNeighbors::kPerVertex;
                  add_chi(std::string(planner.name).append(on_demand ? "_all_pairs" : "_per_vertex"), spec, n,
                          [=](benchmark::State& s) { run_nncd(s, planner, spec, n, other); });
                }(),
                ...);
          },
          kNncdPlanners);
    for (const std::string& spec : kPeerScenarios)
      for (const peers::OmplPeer& peer : peers::ompl_peers())
        add_chi(std::string("ompl_").append(peer.name), spec, n,
                [=, &peer](benchmark::State& s) { run_peer(s, peer, spec, n); });
    for (const std::string& spec : kOpenRoomScenarios) {
      const RrtStarPlanner rrt;
      add_chi(rrt.name, spec, n, [=](benchmark::State& s) { run_nncd(s, rrt, spec, n); });
      for (const peers::OmplPeer& peer : peers::ompl_peers())
        if (std::string_view(peer.name).starts_with("RRTstar"))
          add_chi(std::string("ompl_").append(peer.name), spec, n,
                  [=, &peer](benchmark::State& s) { run_peer(s, peer, spec, n); });
    }
    for (const std::string& spec : with_user_problems(kMeshScenarios)) {
      const RrtStarPlanner rrt;
      add_chi(rrt.name, spec, n, [=](benchmark::State& s) { run_nncd(s, rrt, spec, n); });
      for (const peers::OmplPeer& peer : peers::ompl_peers())
        if (std::string(peer.name) == "RRTstar") {
          add_chi("ompl_RRTstar", spec, n, [=, &peer](benchmark::State& s) { run_peer(s, peer, spec, n); });
          add_chi("ompl_RRTstar_nncd_cd", spec, n,
                  [=, &peer](benchmark::State& s) { run_peer(s, peer, spec, n, true); });
        }
    }
  }
  return true;
}();

}  // namespace
}  // namespace nncd::bench
