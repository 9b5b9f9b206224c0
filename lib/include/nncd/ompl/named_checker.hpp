#pragma once
// A validity checker that knows which nncd checker answers it, so that a run
// record can name it (ompl_checker_name() in ompl/timed_primitives.hpp).

#include <string>

namespace nncd {

class OmplNamedChecker {
 public:
  virtual ~OmplNamedChecker() = default;
  /// The registry's name of the checker answering ("fcl", "box", ...).
  virtual std::string checker_name() const = 0;
};

}  // namespace nncd
