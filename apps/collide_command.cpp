// nncd collide: validity of poses read from a CSV file, one line per pose,
// 1 valid, 0 in collision (or out of bounds).

#include <CLI/CLI.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "cli.hpp"
#include "nncd/collision/checker_registry.hpp"
#include "nncd/core/error.hpp"
#include "nncd/io/state_csv.hpp"
#include "nncd/space/spec.hpp"
#include "problem_args.hpp"

namespace nncd::cli {
namespace {

struct CollideArgs {
  ProblemArgs problem;
  std::string poses, checker;
  std::vector<std::string> checker_options;
  std::optional<std::string> bv, margin;  // shorthands of --checker-option bv=..., margin=...
};

int run_collide(const CollideArgs& args, std::ostream& out) {
  const Problem problem = args.problem.load();
  const std::string name = chosen_checker(problem, args.checker);
  ComponentOptions given = ComponentOptions::parse(args.checker_options, "--checker-option");
  for (const auto& [key, value] : {std::pair{"bv", args.bv}, std::pair{"margin", args.margin}}) {
    if (!value) continue;
    const std::string flag = std::string("--") + key;
    if (given.has(key)) throw InputError("give " + flag + " or --checker-option " + key + "=..., not both");
    given.set(key, *value);
    resolve_checker_options(name, ComponentOptions().set(key, *value), flag);  // its error names the shorthand
  }
  const std::unique_ptr<Checker> checker =
      problem.make_checker(name, resolve_checker_options(name, given, "--checker-option"));
  const StateStore poses = read_states_csv_file(args.poses, parse_space_spec(problem.space()).atoms());
  std::string lines;
  lines.reserve(2 * poses.size());
  for (Id i = 0; i < poses.size(); ++i) lines += checker->valid(poses[i]) ? "1\n" : "0\n";
  out << lines;
  return 0;
}

}  // namespace

void add_collide_command(CLI::App& parent, std::ostream& out, int& exit_code) {
  auto args = std::make_shared<CollideArgs>();
  CLI::App* cmd = parent.add_subcommand("collide", "Check poses of a problem: one line per pose, 1 valid, 0 not");
  args->problem.add_to(*cmd);
  cmd->add_option("--poses", args->poses,
                  "CSV of states in the problem's layout (SE3: x,y,z,qx,qy,qz,qw per robot; SE2: x,y,theta)")
      ->required();
  cmd->add_option("--checker", args->checker,
                  "collision checker (default: " + default_checker(false) + ", or " + default_checker(true) +
                      " on the hypercube):\n" + checkers().help());
  cmd->add_option("--checker-option", args->checker_options,
                  "a checker option as key=value (repeatable; the keys are in --checker's list, and `nncd list`)");
  cmd->add_option("--bv", args->bv, "the same as --checker-option bv=BV");
  cmd->add_option("--margin", args->margin, "the same as --checker-option margin=M");
  cmd->callback([args, &out, &exit_code] { exit_code = run_collide(*args, out); });
}

}  // namespace nncd::cli
