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
//
// The OMPL space of a Problem is the library's make_ompl_problem_space().

#include <stdexcept>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>

#include "nncd/ompl/problem.hpp"
#include "nncd/ompl/profile.hpp"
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

}  // namespace nncd::peers
