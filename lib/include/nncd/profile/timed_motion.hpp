#pragma once
// The local planner, timed: a DiscreteMotionValidator over a checker C,
// each valid_motion() timed as Primitive::kLp and counted (lp_a / lp_b by
// label). Same answers, same check order, same MotionStats as the plain LP.
//
//  * C = TimedChecker (the intended use): in_lp is set around each motion,
//    so its CD calls count as CD and as CD inside LP, and are timed the way
//    the TimedChecker times (call by call or batch).
//  * Any other C: the LP's own CD calls are added to the kCdInLp count
//    (untimed, as nothing times C); kCd is whatever C's own wrapper counts.
//
// Nested clocks: when the TimedChecker times each call, a motion's elapsed
// time contains its CD calls' clock pairs in full (about two clock overheads
// each; one overhead is already off each CD time). Those are taken off LP
// too, so lp - cd_in_lp is the LP's own work (interpolation, the bisection
// queue), not the profiler's. LP time never goes below its CD-in-LP time.

#include <type_traits>

#include "nncd/local/discrete_motion.hpp"
#include "nncd/profile/profiler.hpp"
#include "nncd/profile/timed_checker.hpp"

namespace nncd {

/// One LP call timed as Primitive::kLp (time only: the caller counts it),
/// with `cd`'s in_lp set around it and the nested-clock rule above. Cd has
/// in_lp(), set_in_lp(bool) and timed_each_call(), as TimedChecker does;
/// the OMPL motion validator of nncd/ompl/profile.hpp shares this rule.
template <class Cd, class F>
bool time_motion(Profiler& profiler, Cd& cd, F&& motion) {
  Profile& prof = profiler.profile();
  const bool was = cd.in_lp();
  cd.set_in_lp(true);
  struct Restore {
    Cd& c;
    bool was;
    ~Restore() { c.set_in_lp(was); }
  } restore{cd, was};
  if (!profiler.enabled()) return motion();
  const std::uint64_t cd0 = prof.count(Primitive::kCdInLp);
  const double cd_s0 = prof.time(Primitive::kCdInLp);
  const auto t0 = Profiler::Clock::now();
  const bool ok = motion();
  double s = profiler.net_seconds(t0, Profiler::Clock::now());
  if (cd.timed_each_call()) {
    const auto nested = static_cast<double>(prof.count(Primitive::kCdInLp) - cd0);
    const double cd_part = prof.time(Primitive::kCdInLp) - cd_s0;
    s -= 2.0 * nested * profiler.overhead_seconds();
    if (s < cd_part) s = cd_part;
  }
  prof.time(Primitive::kLp) += s;
  return ok;
}

template <Space S, class C = TimedChecker>
class TimedMotionValidator {
 public:
  /// `sweep`: as DiscreteMotionValidator's (may be null).
  TimedMotionValidator(const S& space, C& checker, MotionSpacing spacing, Profiler& profiler,
                       const MotionSweep* sweep = nullptr)
      : checker_(checker), lp_(space, checker, spacing, sweep), profiler_(profiler) {}

  double segment_length() const { return lp_.segment_length(); }
  int segment_count(const double* a, const double* b) const { return lp_.segment_count(a, b); }

  /// Whether a -> b is valid, assuming `a` is (DiscreteMotionValidator).
  bool valid_motion(const double* a, const double* b, MotionLabel label = MotionLabel::kPlain) {
    Profile& prof = profiler_.profile();
    if (label == MotionLabel::kA) ++prof.lp_a;
    if (label == MotionLabel::kB) ++prof.lp_b;
    ++prof.count(Primitive::kLp);
    if constexpr (std::is_same_v<C, TimedChecker>) {
      return time_motion(profiler_, checker_, [&] { return lp_.valid_motion(a, b, label); });
    } else {
      const std::uint64_t cd0 = lp_.stats().total_cd_calls();
      const bool ok = profiler_.time(Primitive::kLp, 0, [&] { return lp_.valid_motion(a, b, label); });
      prof.count(Primitive::kCdInLp) += lp_.stats().total_cd_calls() - cd0;
      return ok;
    }
  }

  const MotionStats& stats() const { return lp_.stats(); }
  void reset_stats() { lp_.reset_stats(); }

  const DiscreteMotionValidator<S, C>& lp() const { return lp_; }
  C& checker() const { return checker_; }

 private:
  C& checker_;
  DiscreteMotionValidator<S, C> lp_;
  Profiler& profiler_;
};

}  // namespace nncd
