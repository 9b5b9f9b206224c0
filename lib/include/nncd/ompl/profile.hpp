#pragma once
// Any OMPL planner on any OMPL problem, profiled the way `nncd plan`
// profiles nncd's planners (the same Profile, chi, accounting rules):
//
//   nncd::OmplProfile p = nncd::profile_solve(*planner, 10.0);  // or a ptc
//   std::cout << p.to_json() << '\n';
//
// The pieces, usable alone (the bench's OMPL peers use them):
//
//   OmplTimedValidityChecker  decorates the problem's StateValidityChecker:
//                             every isValid is CD (Primitive::kCd), and
//                             CD-in-LP while the motion validator is inside
//                             a motion; one clock pair per call, the
//                             calibrated clock overhead taken off.
//   OmplTimedMotionValidator  decorates the problem's MotionValidator: each
//                             checkMotion is LP, timed by time_motion()
//                             (timed_motion.hpp), nncd's nested-clock rule.
//                             Its CD calls reach the checker through the
//                             SpaceInformation, so they are the ones above.
//   OmplCdTimer               what the motion validator needs of the CD
//                             timer (in_lp, timed_each_call): a validity
//                             checker that implements it is taken as
//                             already timed (the bench's, which batch-times
//                             the hypercube's few-ns check) and not wrapped.
//   TimedOmplNn<T>            decorates an ompl::NearestNeighbors<T> by
//                             TimedIndex's rules: add/remove are NN upkeep
//                             (time into kNearest, Profile::nn_upkeep),
//                             nearest -> kNearest, nearestK -> kKNearest,
//                             nearestR -> kRNearest, and each distance
//                             evaluation -> dist_evals (nncd's index counts
//                             its own; an OMPL structure's distance function
//                             is wrapped to count).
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
#include "nncd/profile/profiler.hpp"
#include "nncd/profile/record.hpp"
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

/// Where the TimedOmplNn of one profiled run report (shared with them, so
/// that a decorator outliving the run finds profiler == nullptr and times
/// nothing). The counts are atomic: termination conditions read them.
struct OmplNnTiming {
  Profiler* profiler = nullptr;
  std::atomic<std::size_t> adds{0}, removes{0}, structures{0};
};

/// What TimedOmplNn constructed on this thread wrap (scopes nest).
class OmplProfileScope {
 public:
  /// inner: a std::shared_ptr<ompl::NearestNeighbors<T>> to wrap, taken by
  /// the first TimedOmplNn<T> constructed; the others (and every one when
  /// inner is empty) wrap a new GNATNoThreadSafety, OMPL's default for a
  /// single-threaded planner on a metric space.
  /// context: where a structure with no distance function gets one (the
  /// space's distance on the elements' states; PRM and LazyPRM set none
  /// on a structure they did not create).
  OmplProfileScope(std::shared_ptr<OmplNnTiming> timing, std::any inner = {}, OmplNnContext context = {})
      : timing_(std::move(timing)), inner_(std::move(inner)), context_(std::move(context)), outer_(current_) {
    current_ = this;
  }
  ~OmplProfileScope() { current_ = outer_; }
  OmplProfileScope(const OmplProfileScope&) = delete;
  OmplProfileScope& operator=(const OmplProfileScope&) = delete;

  static OmplProfileScope& current() {
    if (current_ == nullptr) throw std::logic_error("nncd::TimedOmplNn: constructed outside an OmplProfileScope");
    return *current_;
  }

  const std::shared_ptr<OmplNnTiming>& timing() const { return timing_; }

  template <class T>
  std::shared_ptr<ompl::NearestNeighbors<T>> take_inner() {
    using Ptr = std::shared_ptr<ompl::NearestNeighbors<T>>;
    if (auto* inner = std::any_cast<Ptr>(&inner_); inner != nullptr && *inner) {
      Ptr out = std::move(*inner);
      inner_.reset();
      return out;
    }
    return std::make_shared<ompl::NearestNeighborsGNATNoThreadSafety<T>>();
  }

  /// The space's distance between the states of two T (empty if unknown).
  template <class T>
  typename ompl::NearestNeighbors<T>::DistanceFunction space_distance() const {
    return ompl_space_distance<T>(context_.si, ompl_state_of<T>(&context_));
  }

 private:
  std::shared_ptr<OmplNnTiming> timing_;
  std::any inner_;
  OmplNnContext context_;
  OmplProfileScope* outer_;
  static inline thread_local OmplProfileScope* current_ = nullptr;
};

/// An OMPL NN structure, timed and counted by TimedIndex's rules.
template <class T>
class TimedOmplNn final : public ompl::NearestNeighbors<T> {
  using Base = ompl::NearestNeighbors<T>;

 public:
  TimedOmplNn() : TimedOmplNn(OmplProfileScope::current()) {}
  explicit TimedOmplNn(OmplProfileScope& scope)
      : timing_(scope.timing()),
        inner_(scope.take_inner<T>()),
        nncd_(dynamic_cast<const OmplNearestNeighbors<T>*>(inner_.get())) {
    ++timing_->structures;
    if (nncd_) return;  // counts its own evaluations, needs no distance function
    typename Base::DistanceFunction distance = inner_->getDistanceFunction();
    if (!distance) distance = scope.space_distance<T>();
    if (distance) count_evals(distance);
  }

  void setDistanceFunction(const typename Base::DistanceFunction& distance) override {
    Base::setDistanceFunction(distance);
    if (nncd_)
      inner_->setDistanceFunction(distance);
    else
      count_evals(distance);
  }

  bool reportsSortedResults() const override { return inner_->reportsSortedResults(); }
  void clear() override { inner_->clear(); }
  std::size_t size() const override { return inner_->size(); }
  void list(std::vector<T>& out) const override { inner_->list(out); }

  void add(const T& point) override {
    upkeep([&] { inner_->add(point); });
    timing_->adds.fetch_add(1, std::memory_order_relaxed);
  }
  void add(const std::vector<T>& points) override {
    upkeep([&] { inner_->add(points); });
    timing_->adds.fetch_add(points.size(), std::memory_order_relaxed);
  }
  bool remove(const T& point) override {
    const bool removed = upkeep([&] { return inner_->remove(point); });
    if (removed) timing_->removes.fetch_add(1, std::memory_order_relaxed);
    return removed;
  }

  T nearest(const T& q) const override {
    return timed(Primitive::kNearest, 1, [&] { return inner_->nearest(q); });
  }
  void nearestK(const T& q, std::size_t k, std::vector<T>& out) const override {
    timed(Primitive::kKNearest, 1, [&] { inner_->nearestK(q, k, out); });
  }
  void nearestR(const T& q, double r, std::vector<T>& out) const override {
    timed(Primitive::kRNearest, 1, [&] { inner_->nearestR(q, r, out); });
  }

  const std::shared_ptr<ompl::NearestNeighbors<T>>& inner() const { return inner_; }

 private:
  template <class F>
  decltype(auto) timed(Primitive p, std::uint64_t calls, F&& body) const {
    Profiler* profiler = timing_->profiler;
    if (profiler == nullptr) return body();
    // nncd's index counts its own evaluations: take the growth (TimedIndex's way).
    struct Evals {
      const OmplNearestNeighbors<T>* nncd;
      Profile& profile;
      std::uint64_t before;
      ~Evals() {
        if (nncd) profile.dist_evals += nncd->distance_evaluations() - before;
      }
    } evals{nncd_, profiler->profile(), nncd_ ? nncd_->distance_evaluations() : 0};
    return profiler->time(p, calls, std::forward<F>(body));
  }

  template <class F>
  decltype(auto) upkeep(F&& body) {
    if (Profiler* profiler = timing_->profiler) ++profiler->profile().nn_upkeep;
    return timed(Primitive::kNearest, 0, std::forward<F>(body));
  }

  void count_evals(const typename Base::DistanceFunction& distance) {
    inner_->setDistanceFunction([timing = timing_, distance](const T& a, const T& b) {
      if (Profiler* profiler = timing->profiler) ++profiler->profile().dist_evals;
      return distance(a, b);
    });
  }

  std::shared_ptr<OmplNnTiming> timing_;
  std::shared_ptr<ompl::NearestNeighbors<T>> inner_;
  const OmplNearestNeighbors<T>* nncd_;  // inner_ when it is nncd's adapter
};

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
  Profile profile;

  double chi() const { return profile.chi(); }

  /// One JSON object with `nncd plan`'s record keys (profile/record.hpp:
  /// time_s, counts, chi, clock_overhead_ns, timing_notes) and the run's.
  std::string to_json() const {
    nlohmann::ordered_json json;
    json["planner"] = planner;
    json["status"] = status.asString();
    json["solved"] = solved;
    json["cost"] = solved ? nlohmann::ordered_json(cost) : nlohmann::ordered_json(nullptr);
    json["vertices"] = vertices;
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
