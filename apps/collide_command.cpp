// nncd collide: validity of poses read from a CSV file, one line per pose,
// 1 valid, 0 in collision (or out of bounds).

#include <CLI/CLI.hpp>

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
  std::string poses, checker, bv = "OBBRSS";
  double margin = 0.0;
};

int run_collide(const CollideArgs& args, std::ostream& out) {
  const Problem problem = args.problem.load();
  CheckerOptions options;
  options.margin = args.margin;
  options.bv = parse_bv_kind(args.bv);
  const std::unique_ptr<Checker> checker = problem.make_checker(args.checker, options);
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
                  "collision checker (default: fcl, or hypercube on the hypercube):\n" + checkers().help());
  cmd->add_option("--bv", args->bv, "FCL bounding volume: OBBRSS (default), OBB, RSS, kIOS, AABB");
  cmd->add_option("--margin", args->margin, "inflate the robots by this distance")->check(CLI::NonNegativeNumber);
  cmd->callback([args, &out, &exit_code] { exit_code = run_collide(*args, out); });
}

}  // namespace nncd::cli
