#pragma once
// CD and LP of an OMPL problem, timed by nncd's rules (part of
// ompl/profile.hpp, which installs them into a planner):
//
//   OmplTimedValidityChecker  decorates the problem's StateValidityChecker:
//                             every isValid is CD (Primitive::kCd), and
//                             CD-in-LP while the motion validator is inside
//                             a motion; one clock pair per call, the
//                             calibrated clock overhead taken off.
//   OmplTimedMotionValidator  decorates the problem's MotionValidator: each
//                             checkMotion is LP, timed by time_motion()
//                             (profile/timed_motion.hpp), nncd's nested-clock
//                             rule. Its CD calls reach the checker through
//                             the SpaceInformation, so they are the ones above.
//   OmplCdTimer               what the motion validator needs of the CD
//                             timer (in_lp, timed_each_call).

#include <memory>
#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include "nncd/core/type_name.hpp"
#include "nncd/ompl/named_checker.hpp"
#include "nncd/profile/profiler.hpp"
#include "nncd/profile/timed_checker.hpp"
#include "nncd/profile/timed_motion.hpp"

namespace nncd {

/// What the LP decorator needs of the CD timer under it.
class OmplCdTimer {
 public:
  virtual ~OmplCdTimer() = default;
  virtual bool in_lp() const = 0;
  virtual void set_in_lp(bool in_lp) = 0;
  /// True when each CD call has its own clock pair (the nested-clock rule).
  virtual bool timed_each_call() const = 0;
};

/// CD: the problem's validity checker, each call timed (see the header).
class OmplTimedValidityChecker final : public ompl::base::StateValidityChecker, public OmplCdTimer {
 public:
  OmplTimedValidityChecker(const ompl::base::SpaceInformationPtr& si, ompl::base::StateValidityCheckerPtr inner,
                           Profiler& profiler)
      : StateValidityChecker(si), inner_(std::move(inner)), profiler_(profiler) {
    specs_ = inner_->getSpecs();
  }

  bool isValid(const ompl::base::State* state) const override {
    return timed([&] { return inner_->isValid(state); });
  }
  bool isValid(const ompl::base::State* state, double& dist) const override {
    return timed([&] { return inner_->isValid(state, dist); });
  }
  bool isValid(const ompl::base::State* state, double& dist, ompl::base::State* valid_state,
               bool& valid_state_available) const override {
    return timed([&] { return inner_->isValid(state, dist, valid_state, valid_state_available); });
  }
  double clearance(const ompl::base::State* state) const override { return inner_->clearance(state); }
  double clearance(const ompl::base::State* state, ompl::base::State* valid_state,
                   bool& valid_state_available) const override {
    return inner_->clearance(state, valid_state, valid_state_available);
  }

  bool in_lp() const override { return in_lp_; }
  void set_in_lp(bool in_lp) override { in_lp_ = in_lp; }
  bool timed_each_call() const override { return profiler_.enabled(); }

  /// isValid calls so far (every overload).
  std::uint64_t calls() const { return calls_; }
  const ompl::base::StateValidityCheckerPtr& inner() const { return inner_; }

 private:
  template <class F>
  bool timed(F&& check) const {
    ++calls_;
    // Disabled, counts only, no clock (Profiler's rule).
    return record_cd_call(profiler_, in_lp_, profiler_.enabled(), std::forward<F>(check));
  }

  ompl::base::StateValidityCheckerPtr inner_;
  Profiler& profiler_;
  bool in_lp_ = false;
  mutable std::uint64_t calls_ = 0;
};

/// What answers `checker`, for the run record: the nncd checker's name
/// (through the timing decorator), else the checker's class without its
/// template arguments ("ompl::app::FCLStateValidityChecker").
inline std::string ompl_checker_name(const ompl::base::StateValidityChecker& checker) {
  if (const auto* timed = dynamic_cast<const OmplTimedValidityChecker*>(&checker); timed != nullptr && timed->inner())
    return ompl_checker_name(*timed->inner());
  if (const auto* named = dynamic_cast<const OmplNamedChecker*>(&checker)) return named->checker_name();
  return class_name(typeid(checker));
}

/// LP: the problem's motion validator, each checkMotion timed as kLp.
class OmplTimedMotionValidator final : public ompl::base::MotionValidator {
 public:
  OmplTimedMotionValidator(const ompl::base::SpaceInformationPtr& si, ompl::base::MotionValidatorPtr inner,
                           OmplCdTimer& cd, Profiler& profiler)
      : MotionValidator(si), inner_(std::move(inner)), cd_(cd), profiler_(profiler) {}

  bool checkMotion(const ompl::base::State* a, const ompl::base::State* b) const override {
    return timed([&] { return inner_->checkMotion(a, b); });
  }
  bool checkMotion(const ompl::base::State* a, const ompl::base::State* b,
                   std::pair<ompl::base::State*, double>& last_valid) const override {
    return timed([&] { return inner_->checkMotion(a, b, last_valid); });
  }

  const ompl::base::MotionValidatorPtr& inner() const { return inner_; }

 private:
  template <class F>
  bool timed(F&& motion) const {
    ++profiler_.profile().count(Primitive::kLp);
    const bool ok = time_motion(profiler_, cd_, std::forward<F>(motion));
    ++(ok ? valid_ : invalid_);
    return ok;
  }

  ompl::base::MotionValidatorPtr inner_;
  OmplCdTimer& cd_;
  Profiler& profiler_;
};

}  // namespace nncd
