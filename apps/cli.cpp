#include "cli.hpp"

#include <CLI/CLI.hpp>

#include "nncd/core/error.hpp"

namespace nncd::cli {
namespace {

// "nncd radius" when the radius subcommand was reached, else "nncd".
std::string command_name(const CLI::App& app) {
  std::string name = "nncd";
  for (const CLI::App* sub : app.get_subcommands()) name += " " + sub->get_name();
  return name;
}

}  // namespace

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app{"nncd: nearest-neighbour search and collision detection in sampling-based motion planning", "nncd"};
  app.require_subcommand(1);
  int exit_code = 0;
  add_radius_command(app, out, exit_code);
  add_nn_command(app, out, exit_code);
  add_collide_command(app, out, exit_code);
  add_scene_command(app, out, exit_code);
  add_plan_command(app, out, exit_code);
  add_merge_command(app, out, exit_code);
  add_list_command(app, out, exit_code);

  if (!args.empty() && !args.front().empty() && args.front()[0] != '-') {
    std::string known;
    for (const CLI::App* sub : app.get_subcommands({})) known += (known.empty() ? "" : ", ") + sub->get_name();
    if (app.get_subcommands([&](const CLI::App* sub) { return sub->get_name() == args.front(); }).empty()) {
      err << "nncd: error: unknown command '" << args.front() << "' (expected one of: " << known << ")\n";
      return 2;
    }
  }
  // CLI11 wants argv in reverse order without the program name.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    err << command_name(app) << ": error: " << e.what() << '\n';
    return 2;
  } catch (const InputError& e) {
    err << command_name(app) << ": error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    err << command_name(app) << ": internal error: " << e.what() << '\n';
    return 1;
  }
  return exit_code;
}

}  // namespace nncd::cli
