// nncd plan: one planner run on a problem, every primitive timed and
// counted, printed as one JSON object (issue 5's schema).

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "nncd/core/error.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/planner/lazy_sprm_star.hpp"
#include "nncd/planner/sprm_star.hpp"
#include "nncd/profile/timed_checker.hpp"
#include "nncd/profile/timed_index.hpp"
#include "nncd/profile/timed_motion.hpp"
#include "nncd/scenario/problem_space.hpp"
#include "nncd/space/spec.hpp"
#include "nncd/volume/radius.hpp"
#include "problem_args.hpp"

namespace nncd::cli {
namespace {

// The planners this build has; the others of issue 5 are not there yet.
const std::vector<std::string> kPlanners = {"sprm_star", "lazy_sprm_star"};

struct PlanArgs {
  ProblemArgs problem;
  std::string planner, connect = "rnn", nn = "kd_tree", checker = "fcl";
  long long n = 1000, iterations = -1;
  double eta = 1.0, res = -1.0, step = -1.0, time_limit = 0.0;
  std::uint64_t seed = 1;
};

nlohmann::ordered_json profile_json(const Profile& p, const PlannerResult& result) {
  nlohmann::ordered_json time, counts;
  time["nn"] = p.time(Primitive::kNearest);
  time["knn"] = p.time(Primitive::kKNearest);
  time["rnn"] = p.time(Primitive::kRNearest);
  time["cd"] = p.time(Primitive::kCd);
  time["lp"] = p.time(Primitive::kLp);
  time["cd_in_lp"] = p.time(Primitive::kCdInLp);
  time["graph"] = p.time(Primitive::kGraph);
  time["other"] = p.other_seconds();
  time["total"] = p.total_seconds;
  counts["nn"] = p.count(Primitive::kNearest);
  counts["knn"] = p.count(Primitive::kKNearest);
  counts["rnn"] = p.count(Primitive::kRNearest);
  counts["cd"] = p.count(Primitive::kCd);
  counts["lp"] = p.count(Primitive::kLp);
  counts["lp_a"] = p.lp_a;
  counts["lp_b"] = p.lp_b;
  counts["cd_in_lp"] = p.count(Primitive::kCdInLp);
  counts["dist_evals"] = p.dist_evals;
  nlohmann::ordered_json out;
  out["time_s"] = time;
  out["counts"] = counts;
  out["chi"] = p.chi();
  out["clock_overhead_ns"] = p.clock_overhead_ns;
  if (!p.timing_notes.empty()) {
    std::string notes = p.timing_notes;
    while (!notes.empty() && notes.back() == '\n') notes.pop_back();
    out["timing_notes"] = notes;
  }
  if (result.radius > 0.0) out["radius"] = result.radius;
  if (result.k > 0) out["k"] = result.k;
  return out;
}

int run_plan(const PlanArgs& args, std::ostream& out) {
  if (std::find(kPlanners.begin(), kPlanners.end(), args.planner) == kPlanners.end()) {
    std::string known;
    for (const std::string& p : kPlanners) known += (known.empty() ? "" : ", ") + p;
    throw InputError("--planner: '" + args.planner + "' is not available; expected one of: " + known);
  }
  if (args.iterations >= 0) throw InputError("--iterations applies to the incremental planners; use --n");
  if (args.res >= 0.0 && args.step >= 0.0) throw InputError("give at most one of --res, --step");
  if (args.n < 1) throw InputError("--n: expected a positive number of samples");
  const Problem problem = args.problem.load();
  PlannerOptions options;
  options.samples = static_cast<std::size_t>(args.n);
  options.connection = parse_connection(args.connect);
  options.eta = args.eta;
  options.seed = args.seed;
  options.time_limit_s = args.time_limit;
  options.spacing = args.step >= 0.0 ? MotionSpacing::step(args.step)
                                     : MotionSpacing::resolution(args.res >= 0.0 ? args.res : 0.01);
  if (!(options.spacing.value > 0.0)) throw InputError("--res/--step: expected a positive spacing");
  const std::unique_ptr<Checker> checker = problem.make_checker(parse_checker_kind(args.checker));

  return with_problem_space(problem, [&](const auto& space) {
    // random_grid needs its radius up front: r_n at the number of samples
    // drawn (an upper bound of the planner's, which counts valid ones).
    NnBackendOptions nn_options;
    nn_options.random_grid.radius =
        connection_radius(space.atoms(), static_cast<double>(options.samples + 2), options.eta, -1.0).r_n;
    StateStore store(space.state_size());
    const std::unique_ptr<NearestNeighbors> raw = make_index(args.nn, space, store, nn_options);
    Profiler profiler(true);
    TimedIndex nn(*raw, profiler);
    // States to probe the cost of one check on (the batch decision).
    Rng probe_rng(options.seed ^ 0x9e3779b97f4a7c15ULL);
    std::vector<double> probes(256 * static_cast<std::size_t>(space.state_size()));
    for (std::size_t i = 0; i < 256; ++i) space.sample(probe_rng, probes.data() + i * space.state_size());
    TimedChecker cd(*checker, profiler, probes);
    TimedMotionValidator lp(space, cd, options.spacing, profiler);
    auto time_graph = [&](auto&& body) { profiler.time(Primitive::kGraph, body); };
    profiler.start();
    const PlannerResult result =
        args.planner == "sprm_star"
            ? sprm_star(space, problem.start, problem.goal, nn, store, cd, lp, options, time_graph)
            : lazy_sprm_star(space, problem.start, problem.goal, nn, store, cd, lp, options, time_graph);
    profiler.stop();

    nlohmann::ordered_json json;
    json["planner"] = args.planner;
    json["scenario"] = problem.name;
    json["dimension"] = dimension_of(parse_space_spec(problem.space).atoms());
    json["n"] = options.samples;
    json["solved"] = result.solved;
    json["cost"] = result.solved ? nlohmann::json(result.cost) : nlohmann::json(nullptr);
    json["path"] = result.path;
    json["connect"] = connection_name(options.connection);
    json["nn_backend"] = args.nn;
    json["vertices"] = result.vertices;
    json["edges"] = result.edges;
    json.update(profile_json(profiler.profile(), result));
    out << json.dump() << '\n';
    return 0;
  });
}

}  // namespace

void add_plan_command(CLI::App& parent, std::ostream& out, int& exit_code) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = parent.add_subcommand("plan", "Run a planner with every primitive timed; one JSON object");
  cmd->add_option("--planner", args->planner, "sprm_star or lazy_sprm_star")->required();
  args->problem.add_to(*cmd);
  cmd->add_option("--n", args->n, "samples (default 1000)");
  cmd->add_option("--iterations", args->iterations, "iterations (incremental planners)");
  cmd->add_option("--connect", args->connect, "rnn (default), knn or rnn-heuristic");
  cmd->add_option("--eta", args->eta, "the tuning factor of Eq. 1 (default 1)")->check(CLI::PositiveNumber);
  cmd->add_option("--res", args->res, "LP resolution, a fraction of the space's extent (default 0.01)");
  cmd->add_option("--step", args->step, "LP step, an absolute C-space distance");
  cmd->add_option("--nn", args->nn, "NN backend: kd_tree (default), gnat, cgal_kd, linear, random_grid");
  cmd->add_option("--checker", args->checker, "fcl (default), box, ccd_gjk or ccd_mpr");
  cmd->add_option("--seed", args->seed, "random seed (default 1)");
  cmd->add_option("--time-limit", args->time_limit, "seconds for sampling and connecting (default: none)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args, &out, &exit_code] { exit_code = run_plan(*args, out); });
}

}  // namespace nncd::cli
