// nncd scene: a problem's geometry as a Wavefront OBJ file (robots at the
// start), and a one-line JSON summary of it; --list names the scenarios.

#include <CLI/CLI.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "nncd/core/error.hpp"
#include "nncd/scenario/scenario.hpp"
#include "nncd/space/spec.hpp"
#include "problem_args.hpp"

namespace nncd::cli {
namespace {

struct SceneArgs {
  ProblemArgs problem;
  std::string out_path;
  bool list = false;
};

int run_scene(const SceneArgs& args, std::ostream& out) {
  if (args.list) {
    out << scenario_help();
    return 0;
  }
  const Problem problem = args.problem.load();
  if (!args.out_path.empty()) {
    std::ofstream file(args.out_path);
    if (!file) throw InputError("--out: cannot write '" + args.out_path + "'");
    problem.write_obj(file);
    file.flush();
    if (!file) throw InputError("--out: failed writing '" + args.out_path + "'");
  }
  nlohmann::ordered_json summary;
  summary["name"] = problem.name;
  summary["space"] = problem.space();
  summary["dimension"] = dimension_of(parse_space_spec(problem.space()).atoms());
  summary["robots"] = problem.hypercube ? 1 : problem.scene->robot_count();
  summary["m"] = problem.triangle_count();
  summary["lower"] = problem.lower;
  summary["upper"] = problem.upper;
  if (!problem.robot_bounds.empty()) {
    nlohmann::ordered_json boxes = nlohmann::ordered_json::array();
    for (const Problem::Box& box : problem.robot_bounds) boxes.push_back({{"lower", box.lower}, {"upper", box.upper}});
    summary["robot_bounds"] = boxes;
  }
  summary["start"] = problem.start;
  summary["goal"] = problem.goal;
  if (!args.out_path.empty()) summary["obj"] = args.out_path;
  out << summary.dump() << '\n';
  return 0;
}

}  // namespace

void add_scene_command(CLI::App& parent, std::ostream& out, int& exit_code) {
  auto args = std::make_shared<SceneArgs>();
  CLI::App* cmd = parent.add_subcommand("scene", "Export a problem's geometry as OBJ and summarise it");
  args->problem.add_to(*cmd);
  cmd->add_option("--out", args->out_path, "the OBJ file to write");
  cmd->add_flag("--list", args->list, "list the procedural scenarios and their keys");
  cmd->callback([args, &out, &exit_code] { exit_code = run_scene(*args, out); });
}

}  // namespace nncd::cli
