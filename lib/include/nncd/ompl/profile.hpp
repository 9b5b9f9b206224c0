#pragma once
// Any OMPL planner on any OMPL problem, profiled the way `nncd plan`
// profiles nncd's planners (the same Profile, chi, accounting rules):
//
//   nncd::OmplProfile p = nncd::profile_solve(*planner, 10.0);  // or a ptc
//   std::cout << p.to_json() << '\n';
//
// The pieces, usable alone (the bench's OMPL peers use them):
//
//   OmplTimedValidityChecker, OmplTimedMotionValidator, OmplCdTimer
//                             CD and LP, timed (ompl/timed_primitives.hpp)
//   TimedOmplNn<T>            the planner's NN structure, timed and counted
//                             (ompl/timed_nn.hpp)
//   OmplProfiler              installs all three into a planner and its
//                             SpaceInformation, and takes them out again.
//
// How the planner's NN structure is reached: setNearestNeighbors<NN>() is
// the only public way in, and it default-constructs NN<T>. So OmplProfiler
// takes the planner's current structure (a protected nn_, reached through a
// derived class; kept, so a planner set to nncd's backend stays on it, and
// one on OMPL's default keeps GNAT with its parameters; a planner not set up
// yet has none, and gets GNATNoThreadSafety, what SelfConfig gives a
// single-threaded planner on a metric space), puts it in an
// OmplProfileScope, and calls setNearestNeighbors<TimedOmplNn>(), whose
// constructor wraps what the scope holds. Planners whose static type has no
// setNearestNeighbors (a PlannerPtr from SimpleSetup) are matched against
// OMPL's planners that do (PRM, LazyPRM, RRT, RRTstar, RRTConnect, LBTRRT,
// and their subclasses: PRMstar, LazyPRMstar, InformedRRTstar, ...); any
// other planner runs with NN untimed (its NN time is in "other", and the
// timing notes say so). setNearestNeighbors clears the planner: a profiled
// run is a fresh run. After the OmplProfiler is gone the decorator stays in
// the planner (PRM's connection strategy holds it) but times nothing.
//
// Threads: PRM's solution-checking thread only searches the graph; the
// Profiler, which is not thread-safe, is used from the planner's thread.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/Planner.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include "nncd/ompl/nearest_neighbors.hpp"
#include "nncd/ompl/timed_nn.hpp"
#include "nncd/ompl/timed_primitives.hpp"
#include "nncd/profile/profiler.hpp"
#include "nncd/profile/record.hpp"

namespace nncd {

namespace detail {

template <class P>
concept SetsNearestNeighbors = requires(P& p) {
  p.template setNearestNeighbors<TimedOmplNn>();
};

// The planner's current NN structure, when it is reachable (a protected
// nn_, through PlannerAccess), as a std::any for OmplProfileScope.
template <class P>
std::any current_nn(P& planner) {
  if constexpr (std::is_final_v<P>) {
    return {};
  } else if constexpr (PlannerAccess<P>::kHasNn) {
    return planner.*PlannerAccess<P>::nn();
  } else {
    return {};
  }
}

// Wraps `planner`'s NN structure (the static type's, else OMPL's planners
// that have setNearestNeighbors); false when it found no way in.
template <class P>
bool install_timed_nn(P& planner, const std::shared_ptr<OmplNnTiming>& timing) {
  if constexpr (SetsNearestNeighbors<P>) {
    OmplProfileScope scope(timing, current_nn(planner), ompl_nn_context(planner));
    // PRM and LazyPRM 1.5.2 warn "will clear all states" when the structure
    // is *empty* (an inverted test): quiet for this call, which clears
    // nothing a user would miss (OMPL's log level is process-wide).
    const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
    if (level < ompl::msg::LOG_ERROR) ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    planner.template setNearestNeighbors<TimedOmplNn>();
    ompl::msg::setLogLevel(level);
    return true;
  } else {
    namespace og = ompl::geometric;
    const auto as = [&]<class Q>(Q*) {
      auto* q = dynamic_cast<Q*>(&planner);
      return q != nullptr && install_timed_nn(*q, timing);
    };
    return as(static_cast<og::PRM*>(nullptr)) || as(static_cast<og::LazyPRM*>(nullptr)) ||
           as(static_cast<og::RRTstar*>(nullptr)) || as(static_cast<og::RRT*>(nullptr)) ||
           as(static_cast<og::RRTConnect*>(nullptr)) || as(static_cast<og::LBTRRT*>(nullptr));
  }
}

}  // namespace detail

/// Installs the instrumentation into a planner whose problem definition is
/// set (see the header comment), for the object's lifetime: the validity
/// checker and motion validator are restored by the destructor; the NN
/// decorator stays, inert. Times go to `profiler` (one of its own if none).
class OmplProfiler {
 public:
  template <class P>
  explicit OmplProfiler(P& planner, Profiler* profiler = nullptr)
      : planner_(planner),
        own_(profiler ? nullptr : std::make_unique<Profiler>(true)),
        profiler_(profiler ? *profiler : *own_),
        si_(planner.getSpaceInformation()),
        timing_(std::make_shared<OmplNnTiming>()) {
    timing_->profiler = &profiler_;
    if (!si_->isSetup()) si_->setup();
    checker0_ = si_->getStateValidityChecker();
    motion0_ = si_->getMotionValidator();
    auto* cd = dynamic_cast<OmplCdTimer*>(checker0_.get());
    if (cd == nullptr) {
      auto timed = std::make_shared<OmplTimedValidityChecker>(si_, checker0_, profiler_);
      cd_ = timed.get();
      cd = timed.get();
      si_->setStateValidityChecker(timed);
    }
    si_->setMotionValidator(std::make_shared<OmplTimedMotionValidator>(si_, motion0_, *cd, profiler_));
    si_->setup();
    // Before the planner's setup() where possible: setNearestNeighbors on
    // a planner set up already sets it up again, which OMPL warns about.
    const bool installed = detail::install_timed_nn(planner, timing_);
    {
      // A planner that builds its structure in setup() (the bench's FMT
      // subclass) may construct a TimedOmplNn there: it finds this scope.
      OmplProfileScope scope(timing_);
      if (!planner.isSetup()) planner.setup();
    }
    if (!installed && timing_->structures == 0)
      profiler_.profile().timing_notes +=
          "NN: " + planner.getName() + " has no setNearestNeighbors; its NN time is in other\n";
  }
  ~OmplProfiler() {
    timing_->profiler = nullptr;
    if (cd_ != nullptr) si_->setStateValidityChecker(checker0_);
    si_->setMotionValidator(motion0_);
    si_->setup();
  }
  OmplProfiler(const OmplProfiler&) = delete;
  OmplProfiler& operator=(const OmplProfiler&) = delete;

  /// profiler().start(), the planner's solve, profiler().stop().
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) {
    profiler_.start();
    struct Stop {
      Profiler& p;
      ~Stop() { p.stop(); }
    } stop{profiler_};
    return planner_.solve(ptc);
  }

  Profiler& profiler() const { return profiler_; }
  const Profile& profile() const { return profiler_.profile(); }
  /// Points added to the planner's NN structures (its samples / milestones),
  /// and in them now.
  std::size_t nn_adds() const { return timing_->adds.load(std::memory_order_relaxed); }
  std::size_t nn_size() const { return nn_adds() - timing_->removes.load(std::memory_order_relaxed); }
  /// The planner's NN backend: nncd's name ("kd_tree"), OMPL's class
  /// ("ompl::NearestNeighborsGNATNoThreadSafety"), or empty when untimed.
  const std::string& nn_backend() const { return timing_->backend; }
  /// What answers the validity checks (ompl_checker_name()).
  std::string checker_name() const { return ompl_checker_name(*checker0_); }
  /// The CD decorator this installed (nullptr when the checker was timed already).
  const OmplTimedValidityChecker* checker() const { return cd_; }

 private:
  ompl::base::Planner& planner_;
  std::unique_ptr<Profiler> own_;
  Profiler& profiler_;
  ompl::base::SpaceInformationPtr si_;
  std::shared_ptr<OmplNnTiming> timing_;
  ompl::base::StateValidityCheckerPtr checker0_;
  ompl::base::MotionValidatorPtr motion0_;
  OmplTimedValidityChecker* cd_ = nullptr;
};

/// One profiled run's result: what `nncd plan` reports for its planners.
struct OmplProfile {
  std::string planner;
  ompl::base::PlannerStatus status;
  bool solved = false;       // an exact solution
  double cost = 0.0;         // the solution path's cost under the objective (0 when not solved)
  std::size_t vertices = 0;  // points in the planner's NN structures at the end
  std::string nn_backend;    // OmplProfiler::nn_backend(); empty: NN untimed
  std::string checker;       // OmplProfiler::checker_name()
  Profile profile;

  double chi() const { return profile.chi(); }

  /// One JSON object with `nncd plan`'s record keys (profile/record.hpp:
  /// time_s, counts, chi, clock_overhead_ns, timing_notes) and the run's:
  /// planner, status, solved, cost, vertices, nn_backend, checker, stack.
  std::string to_json() const {
    nlohmann::ordered_json json;
    json["planner"] = planner;
    json["status"] = status.asString();
    json["solved"] = solved;
    json["cost"] = solved ? nlohmann::ordered_json(cost) : nlohmann::ordered_json(nullptr);
    json["vertices"] = vertices;
    json["nn_backend"] = nn_backend.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(nn_backend);
    json["checker"] = checker;
    json["stack"] = "ompl";
    write_profile(profile, json);
    return json.dump();
  }
};

/// One call: solves with the planner (its problem definition set) until
/// `ptc`, every primitive profiled, and restores the problem's checker and
/// motion validator. The run starts afresh (see the header comment).
template <class P>
OmplProfile profile_solve(P& planner, const ompl::base::PlannerTerminationCondition& ptc) {
  OmplProfile out;
  {
    OmplProfiler profiler(planner);
    out.status = profiler.solve(ptc);
    out.profile = profiler.profile();
    out.vertices = profiler.nn_size();
    out.nn_backend = profiler.nn_backend();
    out.checker = profiler.checker_name();
  }
  out.planner = planner.getName();
  // Solved: a path that ends in the goal (PRM calls an exact path that
  // misses the objective's threshold approximate).
  const auto& pdef = planner.getProblemDefinition();
  const auto* path = pdef->hasSolution()
                         ? dynamic_cast<const ompl::geometric::PathGeometric*>(pdef->getSolutionPath().get())
                         : nullptr;
  out.solved = path != nullptr && path->getStateCount() > 0 &&
               pdef->getGoal()->isSatisfied(path->getState(path->getStateCount() - 1));
  if (out.solved) {
    const auto& objective = pdef->getOptimizationObjective();
    out.cost = objective ? path->cost(objective).value() : path->length();
  }
  return out;
}

/// The same with a time limit in seconds.
template <class P>
OmplProfile profile_solve(P& planner, double seconds) {
  return profile_solve(planner, ompl::base::timedPlannerTerminationCondition(seconds));
}

}  // namespace nncd
