#pragma once
// The CD side of the Chi family's OMPL peers (bench_chi.cpp): OMPL's
// planners checking states with the same nncd Checker and TimedChecker as
// an nncd planner run. The rest of the instrumentation (the timed motion
// validator and NN structure) is the library's, nncd/ompl/profile.hpp,
// which takes this checker as already timed (it is an OmplCdTimer).
//
//   TimedValidityChecker     a StateValidityChecker: copies the OMPL state
//                            into nncd's layout (OMPL's value order: x, y, z,
//                            qx, qy, qz, qw per robot) and asks a
//                            TimedChecker, so CD is timed the TimedChecker way
//                            (call by call, or batch for the hypercube's
//                            few-ns check). The copy is not CD time.
//   make_problem_ompl_space  the OMPL space of an nncd Problem, bounded.

#include <stdexcept>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>

#include "nncd/ompl/profile.hpp"
#include "nncd/ompl/space.hpp"
#include "nncd/profile/timed_checker.hpp"
#include "nncd/scenario/problem.hpp"
#include "nncd/space/spec.hpp"

namespace nncd::peers {

/// CD: the OMPL state in nncd's layout, asked of a TimedChecker.
class TimedValidityChecker final : public ompl::base::StateValidityChecker, public OmplCdTimer {
 public:
  TimedValidityChecker(const ompl::base::SpaceInformationPtr& si, TimedChecker& cd)
      : StateValidityChecker(si), cd_(cd), state_(static_cast<std::size_t>(cd.state_size())) {}

  bool isValid(const ompl::base::State* state) const override {
    copy_from_ompl(*si_->getStateSpace(), state, cd_.state_size(), state_.data());
    return cd_.valid(state_.data());
  }

  bool in_lp() const override { return cd_.in_lp(); }
  void set_in_lp(bool in_lp) override { cd_.set_in_lp(in_lp); }
  bool timed_each_call() const override { return cd_.timed_each_call(); }

 private:
  TimedChecker& cd_;
  mutable std::vector<double> state_;
};

/// The OMPL space of a problem: its spec's space (OMPL's classes and default
/// weights, nncd/ompl/space.hpp) with every translation bounded by the
/// problem's box, as nncd's with_problem_space() bounds its typed space.
inline ompl::base::StateSpacePtr make_problem_ompl_space(const Problem& problem) {
  namespace ob = ompl::base;
  ob::StateSpacePtr space = make_ompl_space(parse_space_spec(problem.space()));
  const auto bounds = [&](std::size_t n) {
    if (problem.lower.size() != n || problem.upper.size() != n)
      throw std::invalid_argument("make_problem_ompl_space: the bounds do not match the space");
    ob::RealVectorBounds b(static_cast<unsigned>(n));
    b.low = problem.lower;
    b.high = problem.upper;
    return b;
  };
  const auto bound = [&](ob::StateSpace& s, const auto& self) -> void {
    if (auto* r = dynamic_cast<ob::RealVectorStateSpace*>(&s)) {
      r->setBounds(bounds(r->getDimension()));
    } else if (auto* se3 = dynamic_cast<ob::SE3StateSpace*>(&s)) {
      se3->setBounds(bounds(3));
    } else if (auto* se2 = dynamic_cast<ob::SE2StateSpace*>(&s)) {
      se2->setBounds(bounds(2));
    } else if (auto* compound = dynamic_cast<ob::CompoundStateSpace*>(&s)) {
      for (unsigned i = 0; i < compound->getSubspaceCount(); ++i) self(*compound->getSubspace(i), self);
    }
  };
  bound(*space, bound);
  space->setup();
  return space;
}

}  // namespace nncd::peers
