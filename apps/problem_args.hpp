#pragma once
// The options every command that works on a problem shares:
// (--problem FILE.cfg | --scenario SPEC), exactly one.

#include <string>

#include "nncd/scenario/problem.hpp"

namespace CLI {
class App;
}

namespace nncd::cli {

struct ProblemArgs {
  std::string problem, scenario;

  /// Adds --problem and --scenario to `cmd`.
  void add_to(CLI::App& cmd);
  /// The problem the options name; InputError unless exactly one is given.
  Problem load() const;
};

}  // namespace nncd::cli
