#pragma once
// The options every command that works on a problem shares:
// (--problem FILE.cfg [--copies L [--copies-seed K]] | --scenario SPEC),
// exactly one; and the checker it is checked with (--checker,
// --checker-option).

#include <cstdint>
#include <string>
#include <string_view>

#include "nncd/collision/checker.hpp"
#include "nncd/core/registry.hpp"
#include "nncd/scenario/problem.hpp"

namespace CLI {
class App;
}

namespace nncd::cli {

struct ProblemArgs {
  std::string problem, scenario;
  int copies = 0;  // --copies L: the file's robot in L sections (scenario/sectioned_copies.hpp); 0: as it is
  std::uint64_t copies_seed = 1;

  /// Adds --problem, --scenario, --copies and --copies-seed to `cmd`.
  void add_to(CLI::App& cmd);
  /// The problem the options name; InputError unless exactly one is given.
  Problem load() const;
};

/// The checker `--checker` names, or the problem's default when it names
/// none; an unknown name is an InputError of --checker.
std::string chosen_checker(const Problem& problem, const std::string& given);

/// `given` checked against the checker's option schema; an error names
/// `flag` (the argument the values came from).
CheckerOptions resolve_checker_options(const std::string& checker, const ComponentOptions& given,
                                       std::string_view flag);

}  // namespace nncd::cli
