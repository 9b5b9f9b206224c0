// CD and LP on the paper's scenarios, nncd's checkers against FCL called
// the way OMPL.app calls it, on the same poses in the same run.
//
//   CD/<scenario spec>/<checker>/m:<m>          one valid() per iteration
//   LP/<scenario spec>/<checker>/res_milli:<r>  one valid_motion() per iteration,
//   LP/<scenario spec>/<checker>/step_milli:<s>   resolution r/1000 of the extent or STEP s/1000
//
// CD and LP measure a checker per check in its steady state: one with a
// clearance_field option has its field built at set-up (clearance_field=on;
// under its default, lazy, a run builds it once its traversals have cost as
// much, docs/DESIGN.md). <checker>_nofield (fcl_nofield) is that checker
// without its clearance test (CD, and LP at res_milli:10): what the test
// adds or costs on each problem. CDSetup runs the scene's default checker
// with its default options, and the peer; LP every checker of surfaces (as
// FCL) and the hypercube's.
// Scenarios are the paper's four and the OMPL.app-format problems of data/
// (cfg:<name>), and the user's own .cfg files named in NNCD_BENCH_PROBLEMS
// (bench_problems.hpp; e.g. OMPL.app's resources/3D), cfg:<file name>. Checkers: fcl (nncd), omplapp_fcl (the peer),
// box, ccd_gjk, ccd_mpr where the scene has the shapes they need, hypercube on the hypercube. Poses are uniform samples
// of the problem's space (fixed seed), cycled; motions go from a valid sample a twentieth of the space's extent towards
// another sample.
//   CDSetup/<scenario spec>/<checker>           problem load (meshes through
//                                                 assimp) to the first answer
// Counters (machine independent, from the pool, untimed):
//   valid        fraction of the pool that is valid
//   narrow_phase exact geometric tests per check
//   cleared      bodies cleared of the world without one, per check
//   proven_contact  contacts proven without one, per check
//   sphere_rejects, box_tests, triangle_tests  per check (nncd's fcl): node
//                pairs set apart by their spheres, FCL box tests, FCL
//                triangle tests
//   field_lookups  clearance-field lookups per check (nncd's fcl)
//   mismatches   poses of the pool on which the checker and the peer disagree
//   n_cd_in_lp   CD calls per motion (LP)

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string_view>
#include <vector>

#include "bench_problems.hpp"
#include "nncd/collision/checker_registry.hpp"
#include "nncd/collision/clearance_field.hpp"
#include "nncd/collision/fcl_checker.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/scenario/problem_space.hpp"
#include "peers/omplapp_fcl.hpp"

namespace nncd::bench {
namespace {

constexpr int kPosePool = 1024;
constexpr int kMotionPool = 256;
constexpr std::uint64_t kSeed = 20161;

const std::vector<std::string> kScenarios = {
    "hypercube:d=2,mu=0.25",
    "hypercube:d=8,mu=0.25",
    "hypercube:d=32,mu=0.25",
    "grid3d:cells=2",
    "grid3d:cells=3",
    "grid3d:cells=4",
    "grid3d:cells=6",
    "random_polygons:polygons=5",
    "random_polygons:polygons=10",
    "random_polygons:polygons=20",
    "random_polygons:polygons=40",
    "cubicles:robots=1",
    "cubicles:robots=2",
    "cubicles:robots=4",
    "cubicles:robots=6",
    // OMPL.app-format problems of data/problems, loaded through assimp; the
    // last four have the character of OMPL.app's own 3D problems (large and
    // many-part meshes, narrow passages; data/README.md).
    "cfg:wall_hole",
    "cfg:l_slot",
    "cfg:maze_planar",
    "cfg:puzzle",
    "cfg:apartment",
    "cfg:spiral",
    "cfg:bug_trap",
};

// A scenario with its pose pool, built once per run.
struct Workload {
  Problem problem;
  int state_size = 0;
  double extent = 0.0;
  std::vector<double> poses;          // kPosePool states
  std::vector<double> motion_starts;  // kMotionPool valid states
  std::vector<double> motion_ends;    // a twentieth of the extent away from each start
};

const Workload& workload(const std::string& spec) {
  static std::map<std::string, std::unique_ptr<Workload>> cache;
  auto& slot = cache[spec];
  if (slot) return *slot;
  auto w = std::make_unique<Workload>();
  w->problem = load_problem(spec);
  w->state_size = w->problem.state_size();
  std::unique_ptr<Checker> truth = w->problem.make_checker();
  with_problem_space(w->problem, [&](const auto& space) {
    Rng rng(kSeed);
    const std::size_t n = static_cast<std::size_t>(w->state_size);
    w->extent = space.extent();
    w->poses.resize(kPosePool * n);
    for (int i = 0; i < kPosePool; ++i) space.sample(rng, &w->poses[i * n]);
    std::vector<double> far(n);
    for (int i = 0; i < kMotionPool; ++i) {
      std::vector<double> a(w->problem.start);
      for (int attempt = 0; attempt < 10000; ++attempt) {
        space.sample(rng, a.data());
        if (truth->valid(a.data())) break;
        a = w->problem.start;  // a scene with almost no free space falls back on the start
      }
      space.sample(rng, far.data());
      std::vector<double> b(n);
      const double d = space.distance(a.data(), far.data());
      space.interpolate(a.data(), far.data(), d > 0 ? std::min(1.0, 0.05 * w->extent / d) : 0.0, b.data());
      w->motion_starts.insert(w->motion_starts.end(), a.begin(), a.end());
      w->motion_ends.insert(w->motion_ends.end(), b.begin(), b.end());
    }
  });
  slot = std::move(w);
  return *slot;
}

constexpr std::string_view kNoField = "_nofield";
constexpr const char* kPeer = "omplapp_fcl";

// The checker under "<name>_nofield", or empty for any other name.
std::string nofield_base(const std::string& name) {
  if (!name.ends_with(kNoField)) return "";
  const std::string base = name.substr(0, name.size() - kNoField.size());
  const CheckerEntry* entry = checkers().find(base);
  return entry != nullptr && entry->info.option("clearance_field") != nullptr ? base : "";
}

// The checker under `name`, in its steady state (a clearance field built at
// set-up) or, for `as_set_up`, with the registry's defaults.
std::unique_ptr<Checker> make_bench_checker(const Problem& problem, const std::string& name, bool as_set_up = false) {
  if (name == kPeer) return std::make_unique<peers::OmplAppFclChecker>(*problem.scene);
  CheckerOptions options;
  if (const std::string base = nofield_base(name); !base.empty()) {  // the traversal alone
    options.clearance_field = ClearanceFieldMode::kOff;
    return problem.make_checker(base, options);
  }
  const CheckerEntry* entry = checkers().find(name);
  if (!as_set_up && entry != nullptr && entry->info.option("clearance_field") != nullptr)
    options.clearance_field = ClearanceFieldMode::kOn;
  return problem.make_checker(name, options);
}

// The "<name>_nofield" variants of the checkers of `problem`.
std::vector<std::string> nofield_checkers_for(const Problem& problem) {
  std::vector<std::string> out;
  if (problem.hypercube) return out;
  for (const std::string& name : checkers_for(*problem.scene))
    if (checkers().at(name).info.option("clearance_field") != nullptr) out.push_back(name + std::string(kNoField));
  return out;
}

// Whether the LP sweep runs `checker`: FCL's semantics (nncd's and the peer)
// and the hypercube's, not the analytic solids.
bool sweeps_lp(const std::string& checker) {
  const CheckerEntry* entry = checkers().find(checker);
  return checker == kPeer || (entry != nullptr && (entry->info.has("surfaces") || entry->info.has("hypercube")));
}

// The checkers that apply to a problem (the registry's, with FCL as OMPL.app
// calls it, the peer, right after nncd's fcl).
std::vector<std::string> bench_checkers_for(const Problem& problem) {
  if (problem.hypercube) return {problem.default_checker()};
  std::vector<std::string> out = checkers_for(*problem.scene);
  std::erase(out, std::string(kPeer));
  out.insert(out.begin() + 1, kPeer);
  return out;
}

// The checker of the family being run, built once (models, fields).
Checker& cached_checker(const std::string& spec, const std::string& name) {
  static std::string key;
  static std::unique_ptr<Checker> checker;
  if (key != spec + "/" + name || !checker) {
    checker.reset();
    checker = make_bench_checker(workload(spec).problem, name);
    key = spec + "/" + name;
  }
  return *checker;
}

void run_cd(benchmark::State& state, const std::string& spec, const std::string& name) {
  const Workload& w = workload(spec);
  Checker& checker = cached_checker(spec, name);
  const std::size_t n = static_cast<std::size_t>(w.state_size);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(checker.valid(&w.poses[(i % kPosePool) * n]));
    ++i;
  }
  // Counters from the whole pool, untimed, on a fresh checker: what a
  // checker learns as it runs (the clearance gate, the last contact and
  // front) depends on how many timed iterations came first, and the
  // counters must not. Answers compared with the peer (with FCL's own
  // answer on the hypercube, which has no FCL peer).
  std::unique_ptr<Checker> peer =
      w.problem.hypercube ? nullptr : std::make_unique<peers::OmplAppFclChecker>(*w.problem.scene);
  std::unique_ptr<Checker> counted = make_bench_checker(w.problem, name);
  int valid = 0, mismatches = 0;
  for (int p = 0; p < kPosePool; ++p) {
    const bool answer = counted->valid(&w.poses[p * n]);
    valid += answer;
    if (peer) mismatches += answer != peer->valid(&w.poses[p * n]);
  }
  state.counters["valid"] = double(valid) / kPosePool;
  state.counters["narrow_phase"] = double(counted->stats().narrow_phase) / kPosePool;
  state.counters["cleared"] = double(counted->stats().certified_free) / kPosePool;
  state.counters["proven_contact"] = double(counted->stats().certified_contact) / kPosePool;
  state.counters["field_lookups"] = double(counted->stats().field_lookups) / kPosePool;
  state.counters["sphere_rejects"] = double(counted->stats().sphere_rejects) / kPosePool;
  state.counters["box_tests"] = double(counted->stats().box_tests) / kPosePool;
  state.counters["triangle_tests"] = double(counted->stats().triangle_tests) / kPosePool;
  state.counters["mismatches"] = mismatches;
  state.counters["n_cd"] = 1;
}

void run_lp(benchmark::State& state, const std::string& spec, const std::string& name, MotionSpacing spacing) {
  const Workload& w = workload(spec);
  Checker& checker = cached_checker(spec, name);
  const std::size_t n = static_cast<std::size_t>(w.state_size);
  with_problem_space(w.problem, [&](const auto& space) {
    DiscreteMotionValidator lp(space, checker, spacing);
    std::size_t i = 0;
    for (auto _ : state) {
      const std::size_t m = (i++ % kMotionPool) * n;
      benchmark::DoNotOptimize(lp.valid_motion(&w.motion_starts[m], &w.motion_ends[m]));
    }
    // Counted on a fresh checker, as in run_cd.
    std::unique_ptr<Checker> counted = make_bench_checker(w.problem, name);
    DiscreteMotionValidator counting(space, *counted, spacing);
    int valid = 0;
    for (int m = 0; m < kMotionPool; ++m)
      valid += counting.valid_motion(&w.motion_starts[m * n], &w.motion_ends[m * n]);
    state.counters["valid"] = double(valid) / kMotionPool;
    state.counters["n_cd_in_lp"] = double(counting.stats().total_cd_calls()) / kMotionPool;
    state.counters["cleared"] = double(counted->stats().certified_free) / kMotionPool;
    state.counters["field_lookups"] = double(counted->stats().field_lookups) / kMotionPool;
    state.counters["box_tests"] = double(counted->stats().box_tests) / kMotionPool;
    state.counters["n_lp"] = 1;
  });
}

// Load to first answer, nothing reused: the problem is read again and the
// process-wide field cache emptied, so every iteration builds everything.
void run_setup(benchmark::State& state, const std::string& spec, const std::string& name) {
  const Workload& w = workload(spec);
  for (auto _ : state) {
    clear_shared_clearance_fields();
    const Problem problem = load_problem(spec);
    std::unique_ptr<Checker> checker = make_bench_checker(problem, name, /*as_set_up=*/true);
    benchmark::DoNotOptimize(checker->valid(w.poses.data()));
  }
  clear_shared_clearance_fields();
  state.counters["m"] = double(w.problem.triangle_count());
}

template <class F>
void add(const std::string& name, F body) {
  add_guarded(name, std::move(body))->Unit(benchmark::kMicrosecond);
}

const bool registered = [] {
  add_user_problem_errors("CD");
  for (const std::string& spec : with_user_problems(kScenarios)) {
    Problem problem;
    try {
      problem = load_problem(spec);
    } catch (const std::exception& e) {
      add("CD/" + spec, [message = std::string(e.what())](benchmark::State& s) { s.SkipWithError(message.c_str()); });
      continue;
    }
    const std::string canonical = spec.rfind("cfg:", 0) == 0 ? spec : problem.name;
    const std::string m = std::to_string(problem.triangle_count());
    for (const std::string& checker : bench_checkers_for(problem))
      add("CD/" + canonical + "/" + checker + "/m:" + m, [=](benchmark::State& s) { run_cd(s, canonical, checker); });
    for (const std::string& checker : nofield_checkers_for(problem)) {
      add("CD/" + canonical + "/" + checker + "/m:" + m, [=](benchmark::State& s) { run_cd(s, canonical, checker); });
      add("LP/" + canonical + "/" + checker + "/res_milli:10",
          [=](benchmark::State& s) { run_lp(s, canonical, checker, MotionSpacing::resolution(0.01)); });
    }
    if (!problem.hypercube)
      for (const std::string& checker : {problem.default_checker(), std::string(kPeer)})
        add_guarded("CDSetup/" + canonical + "/" + checker,
                    [=](benchmark::State& s) { run_setup(s, canonical, checker); })
            ->Unit(benchmark::kMillisecond)
            ->Iterations(3);
    for (const std::string& checker : bench_checkers_for(problem)) {
      if (!sweeps_lp(checker)) continue;
      for (int r : {2, 5, 10, 20, 50})
        add("LP/" + canonical + "/" + checker + "/res_milli:" + std::to_string(r),
            [=](benchmark::State& s) { run_lp(s, canonical, checker, MotionSpacing::resolution(r / 1000.0)); });
      for (int step : {20, 100})
        add("LP/" + canonical + "/" + checker + "/step_milli:" + std::to_string(step),
            [=](benchmark::State& s) { run_lp(s, canonical, checker, MotionSpacing::step(step / 1000.0)); });
    }
  }
  return true;
}();

}  // namespace
}  // namespace nncd::bench
