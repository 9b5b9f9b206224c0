#pragma once
// OMPL's planners instrumented with nncd's profiler, for the Chi family
// (bench_chi.cpp): the same Profiler, TimedChecker and accounting rules as
// an nncd planner run, plugged into OMPL through its own extension points.
//
//   TimedOmplNn<T, Inner>    an ompl::NearestNeighbors<T> decorator over
//                            Inner (OMPL's GNAT): add/remove -> NN upkeep
//                            (time into kNearest, Profile::nn_upkeep),
//                            nearest -> kNearest, nearestK -> kKNearest,
//                            nearestR -> kRNearest; every evaluation of the
//                            distance function it is given -> dist_evals.
//                            Exactly TimedIndex's rules. Installed with the
//                            planner's setNearestNeighbors<>(), which
//                            default-constructs it: it finds its profiler in
//                            the OmplRunScope that is current on the thread.
//   TimedValidityChecker     a StateValidityChecker: copies the OMPL state
//                            into nncd's layout (OMPL's value order: x, y, z,
//                            qx, qy, qz, qw per robot) and asks a
//                            TimedChecker, so CD is timed the TimedChecker way
//                            (call by call, or batch for the hypercube's
//                            few-ns check). The copy is not CD time.
//   OmplTimedMotionValidator OMPL's DiscreteMotionValidator (unchanged
//                            algorithm) with checkMotion timed as kLp and
//                            the TimedChecker's in_lp set around it, so CD
//                            calls inside LP are CD and CD-in-LP, with
//                            nncd::TimedMotionValidator's nested-clock rule
//                            (restated here: that class wraps nncd's LP
//                            type, not OMPL's). The state copies its CD
//                            calls make are LP's own time, not CD's.
//
// Threads: PRM (and so PRMstar) runs a solution-checking thread next to the
// roadmap thread. That thread only searches the graph (no NN, CD or LP with a
// single goal state), so the Profiler, which is not thread-safe, is touched
// from the planner's main thread only; the counts the termination conditions
// read (OmplRunScope::adds) are atomic because they evaluate there too.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <iostream>  // the GNAT headers use std::cout without including it
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>

#include "nncd/profile/profiler.hpp"
#include "nncd/profile/timed_checker.hpp"
#include "nncd/scenario/problem.hpp"
#include "nncd/space/spec.hpp"
#include "peers/ompl_space.hpp"

namespace nncd::peers {

/// One instrumented OMPL run on this thread: the profiler the timed NN
/// structures report to, and how many points the planner gave them.
class OmplRunScope {
 public:
  explicit OmplRunScope(Profiler& profiler) : profiler_(profiler), outer_(current_) { current_ = this; }
  ~OmplRunScope() { current_ = outer_; }
  OmplRunScope(const OmplRunScope&) = delete;
  OmplRunScope& operator=(const OmplRunScope&) = delete;

  /// The scope the NN structure being constructed reports to.
  static OmplRunScope& current() {
    if (current_ == nullptr) throw std::logic_error("TimedOmplNn: constructed outside an OmplRunScope");
    return *current_;
  }

  Profiler& profiler() const { return profiler_; }
  /// Points added to the planner's NN structures (its samples / milestones).
  std::size_t adds() const { return adds_.load(std::memory_order_relaxed); }
  /// Points in them now (added less removed).
  std::size_t size() const { return adds() - removes_.load(std::memory_order_relaxed); }

  void added(std::size_t k) { adds_.fetch_add(k, std::memory_order_relaxed); }
  void removed() { removes_.fetch_add(1, std::memory_order_relaxed); }

 private:
  Profiler& profiler_;
  OmplRunScope* outer_;
  std::atomic<std::size_t> adds_{0}, removes_{0};
  static inline thread_local OmplRunScope* current_ = nullptr;
};

/// An OMPL NN structure, timed and counted by TimedIndex's rules.
template <class T, class Inner>
class TimedOmplNn final : public ompl::NearestNeighbors<T> {
  using Base = ompl::NearestNeighbors<T>;

 public:
  TimedOmplNn() : scope_(OmplRunScope::current()), profiler_(scope_.profiler()) {}

  void setDistanceFunction(const typename Base::DistanceFunction& distance) override {
    Base::setDistanceFunction(distance);
    Profile& profile = profiler_.profile();
    inner_.setDistanceFunction([&profile, distance](const T& a, const T& b) {
      ++profile.dist_evals;
      return distance(a, b);
    });
  }

  bool reportsSortedResults() const override { return inner_.reportsSortedResults(); }
  void clear() override { inner_.clear(); }
  std::size_t size() const override { return inner_.size(); }
  void list(std::vector<T>& out) const override { inner_.list(out); }

  void add(const T& point) override {
    upkeep([&] { inner_.add(point); });
    scope_.added(1);
  }
  void add(const std::vector<T>& points) override {
    upkeep([&] { inner_.add(points); });
    scope_.added(points.size());
  }
  bool remove(const T& point) override {
    const bool removed = upkeep([&] { return inner_.remove(point); });
    if (removed) scope_.removed();
    return removed;
  }

  T nearest(const T& q) const override {
    return profiler_.time(Primitive::kNearest, [&] { return inner_.nearest(q); });
  }
  void nearestK(const T& q, std::size_t k, std::vector<T>& out) const override {
    profiler_.time(Primitive::kKNearest, [&] { inner_.nearestK(q, k, out); });
  }
  void nearestR(const T& q, double r, std::vector<T>& out) const override {
    profiler_.time(Primitive::kRNearest, [&] { inner_.nearestR(q, r, out); });
  }

 private:
  template <class F>
  decltype(auto) upkeep(F&& body) {
    ++profiler_.profile().nn_upkeep;
    return profiler_.time(Primitive::kNearest, 0, std::forward<F>(body));
  }

  OmplRunScope& scope_;
  Profiler& profiler_;
  Inner inner_;
};

/// OMPL's default NN for the Chi peers (SelfConfig::getDefaultNearestNeighbors
/// on a metric space, single-threaded use), timed.
template <class T>
using TimedGnat = TimedOmplNn<T, ompl::NearestNeighborsGNATNoThreadSafety<T>>;

/// Copies an OMPL state into nncd's layout (state_size values).
inline void copy_from_ompl(const ompl::base::StateSpace& space, const ompl::base::State* state, int state_size,
                           double* out) {
  for (int i = 0; i < state_size; ++i) out[i] = *space.getValueAddressAtIndex(const_cast<ompl::base::State*>(state), i);
}

/// CD: the OMPL state in nncd's layout, asked of a TimedChecker.
class TimedValidityChecker final : public ompl::base::StateValidityChecker {
 public:
  TimedValidityChecker(const ompl::base::SpaceInformationPtr& si, TimedChecker& cd)
      : StateValidityChecker(si), cd_(cd), state_(static_cast<std::size_t>(cd.state_size())) {}

  bool isValid(const ompl::base::State* state) const override {
    copy_from_ompl(*si_->getStateSpace(), state, cd_.state_size(), state_.data());
    return cd_.valid(state_.data());
  }

 private:
  TimedChecker& cd_;
  mutable std::vector<double> state_;
};

/// LP: OMPL's DiscreteMotionValidator, each checkMotion timed as kLp with its
/// CD calls attributed to CD-in-LP (nncd::TimedMotionValidator's rules).
class OmplTimedMotionValidator final : public ompl::base::DiscreteMotionValidator {
 public:
  OmplTimedMotionValidator(const ompl::base::SpaceInformationPtr& si, TimedChecker& cd, Profiler& profiler)
      : DiscreteMotionValidator(si), cd_(cd), profiler_(profiler) {}

  bool checkMotion(const ompl::base::State* a, const ompl::base::State* b) const override {
    return timed([&] { return DiscreteMotionValidator::checkMotion(a, b); });
  }
  bool checkMotion(const ompl::base::State* a, const ompl::base::State* b,
                   std::pair<ompl::base::State*, double>& last_valid) const override {
    return timed([&] { return DiscreteMotionValidator::checkMotion(a, b, last_valid); });
  }

 private:
  template <class F>
  bool timed(F&& motion) const {
    Profile& prof = profiler_.profile();
    ++prof.count(Primitive::kLp);
    const bool was = cd_.in_lp();
    cd_.set_in_lp(true);
    struct Restore {
      TimedChecker& cd;
      bool was;
      ~Restore() { cd.set_in_lp(was); }
    } restore{cd_, was};
    if (!profiler_.enabled()) return motion();
    const std::uint64_t cd0 = prof.count(Primitive::kCdInLp);
    const double cd_s0 = prof.time(Primitive::kCdInLp);
    const auto t0 = Profiler::Clock::now();
    const bool ok = motion();
    double s = profiler_.net_seconds(t0, Profiler::Clock::now());
    if (cd_.timed_each_call()) {  // the nested CD clock pairs are not LP work
      const auto nested = static_cast<double>(prof.count(Primitive::kCdInLp) - cd0);
      s -= 2.0 * nested * profiler_.overhead_seconds();
      s = std::max(s, prof.time(Primitive::kCdInLp) - cd_s0);
    }
    prof.time(Primitive::kLp) += s;
    return ok;
  }

  TimedChecker& cd_;
  Profiler& profiler_;
};

/// The OMPL space of a problem: its spec's space (OMPL's classes and default
/// weights, ompl_space.hpp) with every translation bounded by the problem's
/// box, as nncd's with_problem_space() bounds its typed space.
inline ompl::base::StateSpacePtr make_problem_ompl_space(const Problem& problem) {
  namespace ob = ompl::base;
  ob::StateSpacePtr space = make_ompl_space(parse_space_spec(problem.space));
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
