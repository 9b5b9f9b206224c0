#pragma once
// nncd's collision checker inside OMPL, with one call:
//
//   const nncd::Problem problem = nncd::load_omplapp_problem("wall_hole.cfg");  // or make_scenario(...)
//   auto si = std::make_shared<ompl::base::SpaceInformation>(nncd::make_ompl_problem_space(problem));
//   auto checker = nncd::use_nncd_collision_checker(si, problem);  // FclChecker by default
//   /* ... plan ...; checker->stats().calls, checker->calls() ... */
//
// The pieces:
//
//   OmplSceneValidityChecker  an ompl::base::StateValidityChecker whose
//                             isValid(state) reads the OMPL state into
//                             nncd's layout (one scratch buffer, no
//                             allocation) and asks an nncd Checker.
//   OmplSceneMotionValidator  OMPL's DiscreteMotionValidator, the same
//                             states checked in the same order, without
//                             its allocations per motion (one scratch
//                             state and one queue, reused).
//   use_nncd_collision_checker  installs both into a SpaceInformation and
//                             returns the validity checker (its stats).
//   make_ompl_problem_space / make_ompl_problem_definition
//                             the OMPL space (bounded by the problem's box)
//                             and the start and goal, as OMPL.app builds
//                             them from a .cfg.
//
// State layouts. The OMPL space must hold the problem's values in nncd's
// order (nncd/ompl/space.hpp): x, y, z, qx, qy, qz, qw per SE(3) robot,
// x, y, theta per SE(2) robot, the d coordinates of the hypercube. The
// space is read part by part: RealVectorStateSpace (its n values),
// SO2StateSpace (the angle), SO3StateSpace (x, y, z, w) and any
// CompoundStateSpace of these, nested as deep as it likes. So SE3StateSpace
// (one robot), a CompoundStateSpace of k SE3StateSpace (k robots: how
// OMPL.app's SE3MultiRigidBodyPlanning builds it), their SE(2) twins, a
// hand-made R3 x SO3, and subclasses of these (DubinsStateSpace: the metric
// does not matter for validity) all match. Anything else, or values in
// another order or number (an SE2 space for an SE3 problem, one robot for
// two), is an InputError naming what was expected and what was found,
// thrown before the checker is built or anything is installed.
//
// Bounds. OMPL.app's FCL validity checker answers
// `si->satisfiesBounds(state) && fcl_valid(state)`; so does this one: a
// state out of the OMPL space's bounds (OMPL's test: translations within
// the RealVector bounds up to machine epsilon, a unit quaternion, an angle in
// [-pi, pi]) is invalid without a collision check (counted in
// out_of_space_bounds()). The nncd checker then tests the problem's own box
// (Scene::bounds, closed) as it always does (CheckStats::out_of_bounds). So
// the box that applies is the intersection of the two; with the space of
// make_ompl_problem_space (bounded by the problem's box, as OMPL.app bounds
// it from the same .cfg) the two are the same box.
//
// Motions go through `si->isValid()`, as OMPL's DiscreteMotionValidator's
// do: with the validity checker installed here that is the nncd checker,
// and a decorator put between them (nncd::profile_solve's timed CD, a user's
// extra constraint) sees every check, CD inside LP included.
//
// Lifetime and threads: nncd's checkers hold their own copy of what they
// need of the scene, so the Problem may go once the checker is built. Like
// nncd's checkers, these objects keep scratch space: one planner thread at a
// time (OMPL's single-threaded planners; PRM's second thread only searches
// its graph).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/base/spaces/SO3StateSpace.h>

#include "nncd/collision/checker.hpp"
#include "nncd/core/error.hpp"
#include "nncd/local/motion_sweep.hpp"
#include "nncd/ompl/named_checker.hpp"
#include "nncd/ompl/problem.hpp"
#include "nncd/ompl/space.hpp"
#include "nncd/ompl/state_reader.hpp"
#include "nncd/scenario/problem.hpp"
#include "nncd/scenario/problem_inflation.hpp"
#include "nncd/space/spec.hpp"

namespace nncd {

/// Which nncd checker use_nncd_collision_checker builds (Problem::make_checker).
struct OmplCollisionOptions {
  std::string kind;        // a checker name (collision/checker_registry.hpp); empty: the problem's default
  CheckerOptions checker;  // margin, bounding volume, clearance field
  /// Each checked state of a motion inflated by what the robots sweep on it
  /// (OmplSceneMotionValidator; the checker must take per-robot margins).
  bool per_motion_margins = false;
};

/// isValid(state) = the OMPL space's bounds, then an nncd Checker (see the header).
class OmplSceneValidityChecker final : public ompl::base::StateValidityChecker, public OmplNamedChecker {
 public:
  /// Builds problem.make_checker(options.kind, options.checker) (FclChecker
  /// by default) after checking the layout. Throws InputError when the
  /// space's layout is not the problem's, or the problem lacks what the
  /// checker kind needs.
  OmplSceneValidityChecker(const ompl::base::SpaceInformationPtr& si, const Problem& problem,
                           const OmplCollisionOptions& options = {})
      : OmplSceneValidityChecker(si, problem, nullptr, options) {}

  /// Asks `checker` (any nncd Checker in the problem's state layout: a
  /// BoxChecker, a TimedChecker over one, ...). Throws InputError as above,
  /// or when checker's state size is not the problem's.
  OmplSceneValidityChecker(const ompl::base::SpaceInformationPtr& si, const Problem& problem,
                           std::shared_ptr<Checker> checker)
      : OmplSceneValidityChecker(si, problem, std::move(checker), {}) {}

  bool isValid(const ompl::base::State* state) const override {
    ++calls_;
    if (!space_->satisfiesBounds(state)) {  // OMPL.app's first test
      ++out_of_space_bounds_;
      return false;
    }
    reader_.read(state, values_.data());
    return checker_->valid(values_.data());
  }

  std::string checker_name() const override { return checker_->name(); }

  /// The nncd checker, and its counts (the calls that passed the OMPL bounds).
  Checker& checker() const { return *checker_; }
  const CheckStats& stats() const { return checker_->stats(); }
  /// isValid calls, and those rejected by the OMPL space's bounds alone.
  std::uint64_t calls() const { return calls_; }
  std::uint64_t out_of_space_bounds() const { return out_of_space_bounds_; }
  void reset_stats() {
    calls_ = out_of_space_bounds_ = 0;
    checker_->reset_stats();
  }

  /// The state's values in nncd's layout (the problem's state_size()).
  void to_nncd(const ompl::base::State* state, double* out) const { reader_.read(state, out); }

 private:
  OmplSceneValidityChecker(const ompl::base::SpaceInformationPtr& si, const Problem& problem,
                           std::shared_ptr<Checker> checker, const OmplCollisionOptions& options)
      : StateValidityChecker(si), space_(si->getStateSpace()), reader_(*space_) {
    detail::check_layout(reader_, *space_, problem);
    if (checker == nullptr) checker = problem.make_checker(options.kind, options.checker);
    if (checker->state_size() != reader_.size())
      throw InputError(std::string("nncd::OmplSceneValidityChecker: checker '") + checker->name() + "' takes " +
                       std::to_string(checker->state_size()) + " values per state, problem '" + problem.name +
                       "' has " + std::to_string(reader_.size()));
    checker_ = std::move(checker);
    values_.resize(static_cast<std::size_t>(reader_.size()));
  }

  ompl::base::StateSpacePtr space_;
  detail::OmplStateReader reader_;
  std::shared_ptr<Checker> checker_;
  mutable std::vector<double> values_;  // scratch: the state in nncd's layout
  mutable std::uint64_t calls_ = 0;
  mutable std::uint64_t out_of_space_bounds_ = 0;
};

/// OMPL's DiscreteMotionValidator (OMPL 1.5) without its allocations: the
/// same states, in the same order, through si->isValid(), and the same
/// valid/invalid counts. checkMotion(s1, s2): s2 first, then the interior
/// states j / n (n = the space's validSegmentCount(s1, s2), its longest
/// valid segment) by breadth-first bisection of [1, n - 1]. The lastValid
/// variant: j = 1 .. n - 1 in order, then s2; on the first invalid one,
/// lastValid.second = (j - 1) / n and lastValid.first (when not null) that
/// state. One exception, where OMPL divides by zero: s1 == s2 (n = 0) with
/// s2 invalid gives lastValid.second = 0 (s1), where OMPL's is -inf.
///
/// With per-motion margins (a MotionSweep and the validity checker whose
/// nncd Checker takes them), each checked state gets the margins that
/// cover what the robots sweep around it on this motion, as nncd's local
/// planner gives them (local/motion_sweep.hpp): the same states, in the
/// same order, and the checker's own margin back after each motion.
class OmplSceneMotionValidator final : public ompl::base::MotionValidator {
 public:
  explicit OmplSceneMotionValidator(const ompl::base::SpaceInformationPtr& si)
      : MotionValidator(si), space_(si->getStateSpace()), test_(space_->allocState()) {}
  /// Per-motion margins on `validity`'s checker. Throws InputError when that
  /// checker takes no per-robot margins.
  OmplSceneMotionValidator(const ompl::base::SpaceInformationPtr& si,
                           std::shared_ptr<const OmplSceneValidityChecker> validity, MotionSweep sweep)
      : OmplSceneMotionValidator(si) {
    if (!validity->checker().takes_robot_margins())
      throw InputError("nncd::OmplSceneMotionValidator: the " + validity->checker_name() +
                       " checker takes no per-robot margins, which per-motion margins need");
    const auto values = static_cast<std::size_t>(validity->checker().state_size());
    a_.resize(values), b_.resize(values);
    validity_ = std::move(validity);
    margins_.emplace(std::move(sweep));
  }
  ~OmplSceneMotionValidator() override {
    set_margins(0.0);
    space_->freeState(test_);
  }
  OmplSceneMotionValidator(const OmplSceneMotionValidator&) = delete;
  OmplSceneMotionValidator& operator=(const OmplSceneMotionValidator&) = delete;

  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override {
    // s1 is assumed valid.
    const int n = static_cast<int>(space_->validSegmentCount(s1, s2));
    begin(s1, s2, n);
    bool ok = check(s2, MotionMargins::end_factor(n));
    if (ok && n >= 2) {
      queue_.clear();  // reused: grows only for a motion longer than any before
      queue_.emplace_back(1, n - 1);
      for (std::size_t head = 0; head < queue_.size(); ++head) {
        const auto [lo, hi] = queue_[head];
        const int mid = (lo + hi) / 2;
        space_->interpolate(s1, s2, static_cast<double>(mid) / static_cast<double>(n), test_);
        if (!check(test_, MotionMargins::interior_factor(mid, n))) {
          ok = false;
          break;
        }
        if (lo < mid) queue_.emplace_back(lo, mid - 1);
        if (hi > mid) queue_.emplace_back(mid + 1, hi);
      }
    }
    set_margins(0.0);
    ++(ok ? valid_ : invalid_);
    return ok;
  }

  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override {
    bool ok = true;
    const int n = static_cast<int>(space_->validSegmentCount(s1, s2));
    begin(s1, s2, n);
    const auto fail_after = [&](int j) {  // j: the last valid index
      last_valid.second = n > 0 ? static_cast<double>(j) / static_cast<double>(n) : 0.0;
      if (last_valid.first != nullptr) space_->interpolate(s1, s2, last_valid.second, last_valid.first);
      ok = false;
    };
    for (int j = 1; j < n; ++j) {
      space_->interpolate(s1, s2, static_cast<double>(j) / static_cast<double>(n), test_);
      if (!check(test_, MotionMargins::interior_factor(j, n))) {
        fail_after(j - 1);
        break;
      }
    }
    if (ok && !check(s2, MotionMargins::end_factor(n))) fail_after(n - 1);
    set_margins(0.0);
    ++(ok ? valid_ : invalid_);
    return ok;
  }

  /// States checked by this validator (each one si->isValid call).
  std::uint64_t checks() const { return checks_; }
  /// The largest per-motion margin a check had (0 without them).
  double largest_margin() const { return largest_margin_; }

 private:
  void begin(const ompl::base::State* s1, const ompl::base::State* s2, int n) const {
    if (!margins_ || n < 1) return;
    validity_->to_nncd(s1, a_.data());
    validity_->to_nncd(s2, b_.data());
    margins_->begin(a_.data(), b_.data(), n);
  }

  // factor x each robot's sweep per segment (motion_sweep.hpp); 0: the checker's own.
  void set_margins(double factor) const {
    if (margins_) margins_->apply(validity_->checker(), factor, largest_margin_);
  }

  bool check(const ompl::base::State* state, double factor) const {
    ++checks_;
    set_margins(factor);
    return si_->isValid(state);
  }

  ompl::base::StateSpacePtr space_;
  ompl::base::State* test_;  // the scratch state
  mutable std::vector<std::pair<int, int>> queue_;
  mutable std::uint64_t checks_ = 0;
  // Per-motion margins (null / empty without them).
  std::shared_ptr<const OmplSceneValidityChecker> validity_;
  mutable std::optional<MotionMargins> margins_;
  mutable std::vector<double> a_, b_;  // the motion's ends in nncd's layout
  mutable double largest_margin_ = 0.0;
};

/// Installs an OmplSceneValidityChecker (options.kind, FCL by default) and
/// an OmplSceneMotionValidator into `si`, and returns the checker. Throws
/// InputError, leaving `si` as it was, when the space's layout is not the
/// problem's (see the header). A SpaceInformation set up before is set up
/// again (OMPL's setters clear the flag).
inline std::shared_ptr<OmplSceneValidityChecker> use_nncd_collision_checker(const ompl::base::SpaceInformationPtr& si,
                                                                            const Problem& problem,
                                                                            const OmplCollisionOptions& options = {}) {
  auto checker = std::make_shared<OmplSceneValidityChecker>(si, problem, options);
  auto motion = options.per_motion_margins
                    ? std::make_shared<OmplSceneMotionValidator>(si, checker, problem_motion_sweep(problem))
                    : std::make_shared<OmplSceneMotionValidator>(si);
  const bool was_setup = si->isSetup();
  si->setStateValidityChecker(checker);
  si->setMotionValidator(std::move(motion));
  if (was_setup) si->setup();
  return checker;
}

/// The same with a checker of the user's, in the problem's state layout.
/// With `per_motion_margins`, the motion validator inflates each checked
/// state by what the robots sweep on its motion (OmplSceneMotionValidator;
/// throws InputError when the checker takes no per-robot margins).
inline std::shared_ptr<OmplSceneValidityChecker> use_nncd_collision_checker(const ompl::base::SpaceInformationPtr& si,
                                                                            const Problem& problem,
                                                                            std::shared_ptr<Checker> checker,
                                                                            bool per_motion_margins = false) {
  auto validity = std::make_shared<OmplSceneValidityChecker>(si, problem, std::move(checker));
  auto motion = per_motion_margins
                    ? std::make_shared<OmplSceneMotionValidator>(si, validity, problem_motion_sweep(problem))
                    : std::make_shared<OmplSceneMotionValidator>(si);
  const bool was_setup = si->isSetup();
  si->setStateValidityChecker(validity);
  si->setMotionValidator(std::move(motion));
  if (was_setup) si->setup();
  return validity;
}

}  // namespace nncd
