// nncd plan: one planner run on a problem, every primitive timed and
// counted, printed as one JSON object (docs/DESIGN.md, "The profile record").

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli.hpp"
#include "nncd/collision/checker_registry.hpp"
#include "nncd/core/error.hpp"
#include "nncd/core/format.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/planner/registry.hpp"
#include "nncd/profile/record.hpp"
#include "nncd/profile/timed_checker.hpp"
#include "nncd/profile/timed_index.hpp"
#include "nncd/profile/timed_motion.hpp"
#include "nncd/scenario/problem_inflation.hpp"
#include "nncd/scenario/problem_space.hpp"
#include "nncd/space/spec.hpp"
#include "nncd/volume/radius.hpp"
#include "plan_ompl_stack.hpp"
#include "problem_args.hpp"

namespace nncd::cli {
namespace {

// Progress on stderr for long runs. The planner's CD and LP calls pass
// through these wrappers, outside the timed regions; every 1024 calls one
// clock read, and past 3 s (then every 5 s) one line with the counts so far.
class Progress {
 public:
  explicit Progress(const Profiler& profiler) : profiler_(profiler), start_(Clock::now()), next_(start_ + kFirst) {}

  void tick() {
    if (++calls_ % 1024 != 0) return;
    const auto now = Clock::now();
    if (now < next_) return;
    next_ = now + kEvery;
    const Profile& p = profiler_.profile();
    std::fprintf(stderr, "nncd plan: %.0f s, %llu CD (%llu in LP), %llu LP, %llu NN queries\n",
                 std::chrono::duration<double>(now - start_).count(),
                 static_cast<unsigned long long>(p.count(Primitive::kCd)),
                 static_cast<unsigned long long>(p.count(Primitive::kCdInLp)),
                 static_cast<unsigned long long>(p.count(Primitive::kLp)),
                 static_cast<unsigned long long>(p.count(Primitive::kNearest) + p.count(Primitive::kKNearest) +
                                                 p.count(Primitive::kRNearest) + p.count(Primitive::kAllPairs)));
  }

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::seconds kFirst{3}, kEvery{5};
  const Profiler& profiler_;
  Clock::time_point start_, next_;
  std::uint64_t calls_ = 0;
};

template <class Cd>
struct CdWithProgress {
  Cd& cd;
  Progress& progress;
  bool valid(const double* state) {
    progress.tick();
    return cd.valid(state);
  }
};

template <class Lp>
struct LpWithProgress {
  Lp& lp;
  Progress& progress;
  bool valid_motion(const double* a, const double* b, MotionLabel label) {
    progress.tick();
    return lp.valid_motion(a, b, label);
  }
};

struct PlanArgs {
  ProblemArgs problem;
  std::string planner, connect = connections().default_entry().info.name, nn = default_nn_backend(), checker,
                       new_state_check, neighborhoods, stack = "nncd", inflation;
  std::vector<std::string> nn_options, checker_options;
  long long n = 1000;
  std::optional<long long> iterations;
  bool n_given = false, inflate = false, connect_given = false, nn_given = false, eta_given = false;
  std::optional<double> res, step;  // given or not: any given value is checked
  double eta = 1.0, time_limit = 0.0, range = 0.0;
  std::uint64_t seed = 1;
};

// How --inflate inflates (local/motion_sweep.hpp, scenario/problem_inflation.hpp):
// "motion" (the default: each motion's checked states by what the robots
// sweep on it, on both stacks), "uniform" (one margin for every motion at
// the spacing) or "none" without --inflate.
std::string inflation_mode(const PlanArgs& args) {
  if (!args.inflate) {
    if (!args.inflation.empty()) throw InputError("--inflation applies with --inflate");
    return "none";
  }
  if (args.inflation.empty()) return "motion";
  if (args.inflation != "motion" && args.inflation != "uniform")
    throw InputError("--inflation: '" + args.inflation +
                     "' is not a mode; expected motion (per motion, from what it sweeps) or uniform (one margin)");
  return args.inflation;
}

// Per-motion margins need a checker that takes them (collision/checker.hpp).
void require_robot_margins(const Checker& checker) {
  if (!checker.takes_robot_margins())
    throw InputError("--inflate: the " + checker.name() +
                     " checker takes no per-motion margins; give --inflation uniform or another --checker");
}

// The checker's options from --checker-option and --inflate (under
// `inflation` "uniform", the margin that makes the LP at `spacing` safe);
// both together are an error.
CheckerOptions planned_checker_options(const PlanArgs& args, const std::string& inflation, const Problem& problem,
                                       const std::string& checker, const MotionSpacing& spacing) {
  ComponentOptions given = ComponentOptions::parse(args.checker_options, "--checker-option");
  if (args.inflate && given.has("margin")) throw InputError("give --inflate or --checker-option margin=..., not both");
  if (inflation == "uniform") given.set("margin", problem_inflation_margin(problem, spacing));
  return resolve_checker_options(checker, given, "--checker-option");
}

// The OMPL stack's run (plan_ompl_stack.hpp): what it cannot take is an
// error naming the option, before the problem is loaded.
int run_plan_on_ompl(const PlanArgs& args, std::ostream& out) {
  const auto refuse = [](const std::string& what) { throw InputError("--stack ompl: " + what); };
  if (args.step) refuse("OMPL's motion validator divides motions at a resolution: give --res, not --step");
  if (!args.new_state_check.empty()) refuse("OMPL's motion validator checks the new state in the motion (in-motion)");
  if (!args.neighborhoods.empty()) refuse("OMPL's roadmap planners query one neighbourhood per vertex");
  if (!args.nn_options.empty()) refuse("--nn-option is not passed to OMPL's adapter; name the backend with --nn");
  if (args.connect_given && args.connect != "knn" && args.connect != "rnn" && args.connect != "rnn-heuristic")
    refuse("--connect " + args.connect + " is nncd's; OMPL's planners take knn, rnn or rnn-heuristic");
  const long long n = args.iterations ? *args.iterations : args.n;
  if (n < 1) throw InputError("--n: expected a positive number, got " + std::to_string(n));
  OmplStackRequest request;
  request.planner = args.planner;
  request.n = static_cast<std::size_t>(n);
  if (args.connect_given) request.connection = parse_connection(args.connect);  // else OMPL's default: K-NN
  if (args.eta_given) request.eta = args.eta;
  if (args.nn_given) {
    (void)nn_backends().at(args.nn);  // a known name, or the registry's error
    request.nncd_backend = args.nn;
  }
  request.resolution = args.res.value_or(0.01);
  if (!(request.resolution > 0.0) || !std::isfinite(request.resolution))
    throw InputError("--res: expected a positive spacing, got " + format_number(request.resolution));
  request.range = args.range;
  request.time_limit_s = args.time_limit;
  request.seed = args.seed;
  check_ompl_stack_request(request);
  const Problem problem = args.problem.load();
  request.checker_name = chosen_checker(problem, args.checker);
  const std::string inflation = inflation_mode(args);
  const CheckerOptions checker_options = planned_checker_options(args, inflation, problem, request.checker_name,
                                                                 MotionSpacing::resolution(request.resolution));
  request.margin = checker_options.margin;
  request.per_motion_margins = inflation == "motion";
  std::shared_ptr<Checker> checker = problem.make_checker(request.checker_name, checker_options);
  if (request.per_motion_margins) require_robot_margins(*checker);
  nlohmann::ordered_json json = plan_on_ompl_stack(problem, std::move(checker), request);
  json["inflation"] = inflation;
  out << json.dump() << '\n';
  return 0;
}

int run_plan(const PlanArgs& args, std::ostream& out) {
  if (args.stack == "ompl") return run_plan_on_ompl(args, out);
  if (args.stack != "nncd")
    throw InputError("--stack: '" + args.stack +
                     "' is not a stack; expected nncd (nncd's planners) or ompl "
                     "(OMPL's planners, the paper's stack)");
  const PlannerEntry* planner = planners().find(args.planner);
  if (planner == nullptr)
    throw InputError("--planner: '" + args.planner +
                     "' is not available; expected one of: " + planners().joined_names());
  if (args.res && args.step) throw InputError("give at most one of --res, --step");
  const bool tree = planner->info.has("tree");
  std::string tree_planners;
  for (const PlannerEntry& e : planners().entries())
    if (e.info.has("tree")) tree_planners += (tree_planners.empty() ? "" : " and ") + e.info.name;
  if (args.iterations && !tree)
    throw InputError("--iterations applies to " + tree_planners + "; " + args.planner + " takes --n samples");
  if (args.iterations && args.n_given)
    throw InputError("give at most one of --n, --iterations (for " + args.planner + " they are the same)");
  const long long n = args.iterations ? *args.iterations : args.n;
  if (n < 1)
    throw InputError(args.iterations ? "--iterations: expected a positive number, got " + std::to_string(n)
                                     : "--n: expected a positive number of samples, got " + std::to_string(n));
  const Problem problem = args.problem.load();
  PlannerOptions options;
  options.samples = static_cast<std::size_t>(n);
  if (tree) options.iterations = static_cast<std::size_t>(n);
  options.connection = parse_connection(args.connect);
  options.eta = args.eta;
  options.range = args.range;
  if (!args.new_state_check.empty()) {
    if (!tree) throw InputError("--new-state-check applies to " + tree_planners + ", not " + args.planner);
    options.new_state_check = parse_new_state_check(args.new_state_check);
  }
  if (!args.neighborhoods.empty()) {
    if (tree) throw InputError("--neighborhoods applies to batch planners, not " + args.planner);
    options.neighborhoods = parse_batch_neighbors(args.neighborhoods);
    if (options.neighborhoods == BatchNeighbors::kAllPairs && options.connection == Connection::kKNearest)
      throw InputError("--neighborhoods all-pairs needs R-NN (--connect rnn or rnn-heuristic); K-NN asks per vertex");
  }
  options.seed = args.seed;
  options.time_limit_s = args.time_limit;
  options.spacing = args.step ? MotionSpacing::step(*args.step) : MotionSpacing::resolution(args.res.value_or(0.01));
  if (!(options.spacing.value > 0.0) || !std::isfinite(options.spacing.value))
    throw InputError(std::string(args.step ? "--step" : "--res") + ": expected a positive spacing, got " +
                     format_number(options.spacing.value));
  const std::string checker_name = chosen_checker(problem, args.checker);
  const std::string inflation = inflation_mode(args);
  const CheckerOptions checker_options =
      planned_checker_options(args, inflation, problem, checker_name, options.spacing);
  const std::unique_ptr<Checker> checker = problem.make_checker(checker_name, checker_options);
  std::optional<MotionSweep> sweep;
  if (inflation == "motion") {
    require_robot_margins(*checker);
    sweep = problem_motion_sweep(problem);
  }
  // The queries the planner will ask, checked before any work.
  const NnBackendEntry& backend = nn_backends().at(args.nn);
  // What the planner will do with auto (planner/options.hpp), checked and recorded.
  const BatchNeighbors neighborhoods = resolved_neighbors(options.neighborhoods, planner->info.has("nn_on_demand"));
  const bool all_pairs = !tree && uses_all_pairs(options.connection, neighborhoods);
  for (const char* query : {tree ? "nearest" : "", options.connection == Connection::kKNearest ? "knn"
                                                   : all_pairs                                 ? "all_pairs"
                                                                                               : "within"})
    if (*query != '\0' && !backend.info.has(query))
      throw InputError("--nn " + args.nn + " does not answer " + query + " queries, which " + args.planner +
                       (std::string_view(query) == "nearest" ? "" : " with --connect " + args.connect) + " asks");
  const ComponentOptions given_nn_options = ComponentOptions::parse(args.nn_options, "--nn-option");

  return with_problem_space(problem, [&](const auto& space) {
    // random_grid is designed for one radius: first the query radius at
    // n = samples + 2 (the most vertices a run can have, so the smallest
    // radius); a batch planner re-designs it for its own radius before it
    // builds (NearestNeighbors::expect_radius). K-NN gives it r_n there.
    PlannerOptions grid_rule = options;
    if (grid_rule.connection == Connection::kKNearest) grid_rule.connection = Connection::kRadius;
    const std::size_t n_max = options.samples + 2;
    const ComponentOptions nn_options =
        with_radius(args.nn, given_nn_options, ConnectionSchedule(space, grid_rule, n_max).at(n_max).query_radius);
    StateStore store(space.state_size());
    const std::unique_ptr<NearestNeighbors> raw = make_index(args.nn, space, store, nn_options);
    Profiler profiler(true);
    TimedIndex nn(*raw, profiler);
    // States to probe the cost of one check on (the batch decision).
    Rng probe_rng(options.seed ^ 0x9e3779b97f4a7c15ULL);
    std::vector<double> probes(256 * static_cast<std::size_t>(space.state_size()));
    for (std::size_t i = 0; i < 256; ++i) space.sample(probe_rng, probes.data() + i * space.state_size());
    TimedChecker cd(*checker, profiler, probes);
    TimedMotionValidator lp(space, cd, options.spacing, profiler, sweep ? &*sweep : nullptr);
    auto time_graph = [&](auto&& body) { profiler.time(Primitive::kGraph, body); };
    Progress progress(profiler);
    CdWithProgress<TimedChecker> cd_progress{cd, progress};
    LpWithProgress<decltype(lp)> lp_progress{lp, progress};
    profiler.start();
    const PlannerResult result = with_planner(args.planner, [&](auto descriptor) {
      return descriptor.run(space, problem.start, problem.goal, nn, store, cd_progress, lp_progress, options,
                            time_graph);
    });
    profiler.stop();

    nlohmann::ordered_json json;
    json["planner"] = args.planner;
    json["scenario"] = problem.name;
    json["dimension"] = dimension_of(parse_space_spec(problem.space()).atoms());
    json["n"] = options.samples;
    if (tree) json["iterations"] = options.iterations;
    json["solved"] = result.solved;
    json["cost"] = result.solved ? nlohmann::json(result.cost) : nlohmann::json(nullptr);
    json["path"] = result.path;
    json["connect"] = connection_name(options.connection);
    if (tree) json["new_state_check"] = new_state_check_name(options.new_state_check);
    if (!tree)
      json["neighborhoods"] = batch_neighbors_name(all_pairs ? BatchNeighbors::kAllPairs : BatchNeighbors::kPerVertex);
    json["nn_backend"] = args.nn;
    json["nn_structure"] = raw->structure();  // what the index settled on (auto: per kind where they differ)
    json["checker"] = checker_name;
    json["vertices"] = result.vertices;
    json["edges"] = result.edges;
    json["margin"] = checker_options.margin;
    json["inflation"] = inflation;
    if (sweep) json["sweep_margin_max"] = lp.stats().largest_margin;
    json["stack"] = "nncd";
    write_profile(profiler.profile(), json);
    if (result.radius > 0.0) json["radius"] = result.radius;
    if (result.k > 0) json["k"] = result.k;
    out << json.dump() << '\n';
    return 0;
  });
}

}  // namespace

void add_plan_command(CLI::App& parent, std::ostream& out, int& exit_code) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = parent.add_subcommand("plan", "Run a planner with every primitive timed; one JSON object");
  cmd->add_option("--planner", args->planner, "the planner:\n" + planners().help())->required();
  args->problem.add_to(*cmd);
  cmd->add_option_function<long long>(
      "--n", [args](long long n) { args->n = n, args->n_given = true; },
      "samples (batch planners) or iterations (tree planners); default 1000");
  cmd->add_option_function<long long>(
      "--iterations", [args](long long v) { args->iterations = v; },
      "iterations of a tree planner (the same as --n for it)");
  cmd->add_option_function<std::string>(
      "--connect", [args](const std::string& v) { args->connect = v, args->connect_given = true; },
      "connection scheme (default " + args->connect +
          "; on the OMPL stack knn, OMPL's; rnn there is OMPL's own radius on RRTstar and FMT, Eq. 1's on "
          "PRMstar and LazyPRMstar, which also take rnn-heuristic):\n" +
          connections().help());
  cmd->add_option_function<double>(
         "--eta", [args](double v) { args->eta = v, args->eta_given = true; }, "the tuning factor of Eq. 1 (default 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_option_function<double>(
      "--res", [args](double v) { args->res = v; }, "LP resolution, a fraction of the space's extent (default 0.01)");
  cmd->add_option_function<double>(
      "--step", [args](double v) { args->step = v; }, "LP step, an absolute C-space distance");
  cmd->add_option("--range", args->range,
                  "tree planners: the longest extension, a C-space distance (default: 0.2 x extent, as OMPL)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--new-state-check", args->new_state_check,
                  "tree planners: in-motion (default: the steered state is checked only inside LP-A, as OMPL) "
                  "or separate (a CD call on it before LP-A)");
  cmd->add_option("--neighborhoods", args->neighborhoods,
                  "batch planners' R-NN neighbourhoods: all-pairs (one AP call, the index's self-join), per-vertex "
                  "(one R-NN query per vertex, as OMPL's planners) or auto (default: all-pairs, or per-vertex for "
                  "a planner that asks them on demand, FMT*)");
  cmd->add_option_function<std::string>(
      "--nn", [args](const std::string& v) { args->nn = v, args->nn_given = true; },
      "NN backend (default " + default_nn_backend() + "; on the OMPL stack OMPL's GNAT):\n" + nn_backends().help());
  cmd->add_option("--nn-option", args->nn_options, "an NN backend option as key=value (repeatable; see --nn)");
  cmd->add_option("--checker", args->checker,
                  "collision checker (default: " + default_checker(false) + ", or " + default_checker(true) +
                      " on the hypercube):\n" + checkers().help());
  cmd->add_option("--checker-option", args->checker_options,
                  "a checker option as key=value (repeatable; see --checker)");
  cmd->add_option("--seed", args->seed, "random seed (default 1)");
  cmd->add_flag("--inflate", args->inflate,
                "inflate the robots so that every motion the LP checks at --res/--step is safe (paper Sec. 4.4)");
  cmd->add_option("--inflation", args->inflation,
                  "how --inflate inflates: motion (default; each checked state of a motion by what the robots sweep "
                  "on that motion) or uniform (one margin for every motion at the spacing)");
  cmd->add_option("--stack", args->stack,
                  "nncd (default: nncd's planners) or ompl (OMPL 1.5's planner of the same algorithm, its motion "
                  "validator and NN structure, the checker underneath: the paper's stack; --n as "
                  "nncd/ompl/planners.hpp says)");
  cmd->add_option("--time-limit", args->time_limit, "seconds for sampling and connecting (default: none)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args, &out, &exit_code] { exit_code = run_plan(*args, out); });
}

}  // namespace nncd::cli
