#pragma once
// The `nncd` command-line tool, callable in-process (tests do).
//
//   nncd radius --space SPEC --n N [--eta E] [--free-measure M] [--r R]
//   nncd nn --space SPEC [--backend B] [--nn-option K=V]... --data FILE [--queries FILE]
//           (--nearest | --k K | --r R | --all-pairs R) [--format csv|json]
//   nncd collide (--problem FILE.cfg | --scenario SPEC) --poses FILE
//           [--checker NAME] [--bv BV] [--margin M]
//   nncd scene (--problem FILE.cfg | --scenario SPEC) [--out FILE.obj] | --list
//   nncd plan --planner NAME (--problem F | --scenario S) [--n N] [--connect NAME] [--eta E]
//           [--res R | --step S] [--nn B] [--nn-option K=V]... [--checker NAME] [--seed K] [--inflate]
//           [--stack nncd|ompl]
//   nncd merge --out FILE [--ompl-log DIR] [--allow-partial] SHARD...
//   nncd list [--json]      every registered component (the names above)
//
// --problem FILE.cfg also takes --copies L [--copies-seed K] (the file's
// robot in L sections of its world, scenario/sectioned_copies.hpp).
//
// Exit codes: 0 success, 2 bad arguments or input (one line on `err` that
// names the argument and what was expected), 1 an internal failure.

#include <ostream>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace nncd::cli {

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// One function per subcommand, each in its own <name>_command.cpp: it adds
/// the subcommand and its options to `parent`, and a callback that runs it and
/// stores its exit code.
void add_radius_command(CLI::App& parent, std::ostream& out, int& exit_code);
void add_nn_command(CLI::App& parent, std::ostream& out, int& exit_code);
void add_collide_command(CLI::App& parent, std::ostream& out, int& exit_code);
void add_scene_command(CLI::App& parent, std::ostream& out, int& exit_code);
void add_plan_command(CLI::App& parent, std::ostream& out, int& exit_code);
void add_merge_command(CLI::App& parent, std::ostream& out, int& exit_code);
void add_list_command(CLI::App& parent, std::ostream& out, int& exit_code);

}  // namespace nncd::cli
