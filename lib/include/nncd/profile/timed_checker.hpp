#pragma once
// A checker that times and counts every CD call of the checker it wraps.
//
// Every valid() adds 1 to Primitive::kCd, and also to Primitive::kCdInLp
// while in_lp() is set (TimedMotionValidator sets it around each motion).
// Counts are exact in every mode, enabled or not. Times:
//
//  * Call by call: each valid() is timed with one clock pair and the
//    calibrated clock overhead is taken off (Profiler::time).
//
//  * Batch: for a primitive as short as reading the clock (the hypercube's
//    O(d) check, a few ns against ~20 ns for a clock pair) per-call timing
//    would measure the clock, not the check. Instead valid() only counts,
//    and keeps a uniform reservoir sample (Li's Algorithm L, fixed seed: the
//    cost per call is one compare until the next replacement) of the states
//    it was asked. finish() then runs the wrapped valid() on the reservoir
//    in a tight loop, one clock pair per pass (each pass at least
//    kMinBatchCalls calls, the reservoir repeated if small), kPasses passes,
//    and takes the median per-call cost c. T_CD gets calls x c and
//    T_CD_in_LP gets calls_in_lp x c (the same states are asked inside LP
//    and out, so one cost serves both), and Profile::timing_notes gets one
//    line saying so. Assumes the cost of a check depends on the state and
//    not on the order: the tight loop sees warm caches and trained branch
//    predictors, so c is a lower-side estimate for cache-bound checkers.
//    The timing passes are not in total_seconds (stop() runs finish() after
//    taking the total) and not in stats(). They run at the wrapped checker's
//    own margin: per-motion margins (set_robot_margins) are not replayed.
//
//  * Auto (default): the constructor probes the per-call cost on the
//    caller's probe states (a few hundred; batch-timed, 5 passes) and picks
//    batch when it is below kBatchFactor x the clock overhead, call by call
//    otherwise (also when no probe states are given).
//
// finish() is registered with the Profiler and runs at each stop() (call
// it yourself when reading the profile without stop()). In batch mode it is
// incremental: each call accounts for the calls since the last one.
//
// stats(): calls and invalid are kept live; the other fields are the wrapped
// checker's growth since construction (less the timing passes), refreshed by
// finish() and sync_stats(). The wrapped checker's own stats include the
// probe and the timing passes. A disabled Profiler: counts only, no
// reservoir, no clock. The wrapped checker and the Profiler must outlive
// this object (it registers finish() with the Profiler until destroyed).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "nncd/collision/checker.hpp"
#include "nncd/core/rng.hpp"
#include "nncd/profile/profiler.hpp"

namespace nncd {

enum class CdTiming { kAuto, kCallByCall, kBatch };

/// One CD call by the accounting rule every CD wrapper shares (this file's
/// TimedChecker, nncd/ompl's validity checker): counted in kCd, and in
/// kCdInLp while in_lp; with `timed`, one clock pair around the check, the
/// calibrated overhead off, the same seconds to both.
template <class F>
bool record_cd_call(Profiler& profiler, bool in_lp, bool timed, F&& check) {
  if (!timed) {
    profiler.add(Primitive::kCd, 0.0, 1);
    if (in_lp) profiler.add(Primitive::kCdInLp, 0.0, 1);
    return check();
  }
  const auto t0 = Profiler::Clock::now();
  const bool ok = check();
  const double s = profiler.net_seconds(t0, Profiler::Clock::now());
  profiler.add(Primitive::kCd, s, 1);
  if (in_lp) profiler.add(Primitive::kCdInLp, s, 1);
  return ok;
}

class TimedChecker final : public Checker {
 public:
  static constexpr double kBatchFactor = 25.0;         // batch below 25 x clock overhead
  static constexpr std::size_t kReservoir = 4096;      // states kept for batch timing
  static constexpr std::size_t kMinBatchCalls = 4096;  // calls per timed pass, at least
  static constexpr int kPasses = 20;

  /// probe_states: count x state_size() doubles (kAuto probes on them).
  TimedChecker(Checker& inner, Profiler& profiler, std::span<const double> probe_states = {},
               CdTiming timing = CdTiming::kAuto, std::uint64_t seed = 1);
  ~TimedChecker() override;
  TimedChecker(const TimedChecker&) = delete;
  TimedChecker& operator=(const TimedChecker&) = delete;

  std::string name() const override { return inner_.name(); }
  int state_size() const override { return inner_.state_size(); }

  bool valid(const double* state) override {
    ++calls_;
    ++stats_.calls;
    calls_in_lp_ += in_lp_;
    if (!timed_each_ && batch_ && calls_ == next_keep_) keep(state);
    const bool ok = record_cd_call(profiler_, in_lp_, timed_each_, [&] { return inner_.valid(state); });
    stats_.invalid += !ok;
    return ok;
  }

  bool takes_robot_margins() const override { return inner_.takes_robot_margins(); }
  void set_robot_margins(const double* margins) override { inner_.set_robot_margins(margins); }

  /// Whether valid() is inside an LP call (set by TimedMotionValidator).
  bool in_lp() const { return in_lp_; }
  void set_in_lp(bool in_lp) { in_lp_ = in_lp; }

  /// True when every call is timed with its own clock pair.
  bool timed_each_call() const { return timed_each_; }
  bool batch() const { return batch_; }
  /// The probe's per-call cost in ns (0 when not probed).
  double probe_ns() const { return probe_ns_; }
  /// The last batch per-call cost in ns (0 before finish()).
  double batch_ns() const { return batch_ns_; }

  /// Batch mode: times the reservoir and adds the calls since the last
  /// finish() to the profile (see above). Every mode: refreshes stats().
  void finish();
  void sync_stats();

  Checker& inner() const { return inner_; }
  std::size_t reservoir_size() const { return kept_; }

  /// Median ns per valid() call over `passes` passes on `states` (count x
  /// state_size() doubles), each pass at least min_calls calls, one clock
  /// pair per pass, the clock overhead taken off. 0 when states is empty.
  static double batch_ns_per_call(Checker& checker, std::span<const double> states, int passes,
                                  std::size_t min_calls = kMinBatchCalls);

 private:
  void keep(const double* state);

  Checker& inner_;
  Profiler& profiler_;
  bool in_lp_ = false;
  bool timed_each_ = false;
  bool batch_ = false;
  double probe_ns_ = 0.0, batch_ns_ = 0.0;
  std::uint64_t calls_ = 0, calls_in_lp_ = 0;
  std::uint64_t finished_calls_ = 0, finished_in_lp_ = 0;
  // Reservoir (Algorithm L): calls_ == next_keep_ stores the state.
  Rng rng_;
  std::vector<double> reservoir_;
  std::size_t kept_ = 0;
  std::uint64_t next_keep_ = 1;
  double w_ = 1.0;
  // Stats bookkeeping: the wrapped checker's stats at construction, and what
  // the timing passes added since.
  CheckStats base_{}, timing_{};
  std::size_t note_pos_ = std::string::npos;
  std::string note_;  // our line in timing_notes
};

}  // namespace nncd
