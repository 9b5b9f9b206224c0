#include "problem_args.hpp"

#include <CLI/CLI.hpp>
#include <string>

#include "nncd/collision/checker_registry.hpp"
#include "nncd/core/error.hpp"
#include "nncd/scenario/omplapp_problem.hpp"
#include "nncd/scenario/scenario.hpp"
#include "nncd/scenario/sectioned_copies.hpp"

namespace nncd::cli {

void ProblemArgs::add_to(CLI::App& cmd) {
  cmd.add_option("--problem", problem, "an OMPL.app problem file (.cfg); meshes are found relative to it");
  cmd.add_option("--scenario", scenario, "a procedural scenario, e.g. hypercube:d=8,mu=0.25, grid3d:cells=4");
  cmd.add_option("--copies", copies,
                 "with --problem: L copies of its robot, each bounded by its own section of the world, start and "
                 "goal drawn free in it (the paper's multi-robot set-up; 1.." +
                     std::to_string(SectionedCopies::kMaxCopies) + ")");
  cmd.add_option("--copies-seed", copies_seed, "the seed of --copies' start and goal draws (default 1)");
}

Problem ProblemArgs::load() const {
  if (problem.empty() == scenario.empty()) throw InputError("give exactly one of --problem FILE.cfg, --scenario SPEC");
  if (copies != 0 && problem.empty())
    throw InputError("--copies applies to --problem FILE.cfg; a scenario has its own robot count (robots=...)");
  if (problem.empty()) return make_scenario(scenario);
  Problem one = load_omplapp_problem(problem);
  if (copies == 0) return one;
  try {
    return sectioned_copies(one, {copies, copies_seed});
  } catch (const InputError& e) {
    throw InputError(std::string("--copies: ") + e.what());
  }
}

std::string chosen_checker(const Problem& problem, const std::string& given) {
  const std::string name = given.empty() ? problem.default_checker() : given;
  checkers().at(name);  // an unknown name is an error of --checker, not of its options
  return name;
}

CheckerOptions resolve_checker_options(const std::string& checker, const ComponentOptions& given,
                                       std::string_view flag) {
  try {
    return checker_options(checker, given);
  } catch (const InputError& e) {
    throw InputError(std::string(flag) + ": " + e.what());
  }
}

}  // namespace nncd::cli
