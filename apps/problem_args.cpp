#include "problem_args.hpp"

#include <CLI/CLI.hpp>

#include "nncd/collision/checker_registry.hpp"
#include "nncd/core/error.hpp"
#include "nncd/scenario/omplapp_problem.hpp"
#include "nncd/scenario/scenario.hpp"

namespace nncd::cli {

void ProblemArgs::add_to(CLI::App& cmd) {
  cmd.add_option("--problem", problem, "an OMPL.app problem file (.cfg); meshes are found relative to it");
  cmd.add_option("--scenario", scenario, "a procedural scenario, e.g. hypercube:d=8,mu=0.25, grid3d:cells=4");
}

Problem ProblemArgs::load() const {
  if (problem.empty() == scenario.empty()) throw InputError("give exactly one of --problem FILE.cfg, --scenario SPEC");
  return problem.empty() ? make_scenario(scenario) : load_omplapp_problem(problem);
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
