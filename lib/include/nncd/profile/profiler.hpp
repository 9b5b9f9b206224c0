#pragma once
// The profiler: wall-clock time and counts per primitive into a Profile.
//
// Contract:
//  * time(p, body) runs body() and returns what it returns. Enabled, it
//    reads steady_clock before and after, adds the elapsed seconds minus the
//    calibrated clock overhead (clamped at 0) to p's time, and 1 to p's
//    count. Disabled, it adds 1 to p's count and reads no clock: the cost is
//    one branch and one increment, and every count stays exact, so counts
//    agree whether or not the run was timed (only the times are 0).
//  * time(p, calls, body) is the same with `calls` added to the count
//    (0: time only, e.g. index upkeep that is NN time but not a query).
//  * add(p, seconds, calls) adds measured or estimated work (the batch-timed
//    CD calls of TimedChecker).
//  * start() / stop() measure Profile::total_seconds (added up over several
//    start/stop pairs). They read the clock even when disabled: two reads per
//    run cost nothing, and a run's total is wanted either way. stop() then
//    runs the finishers registered with on_stop() (TimedChecker's batch
//    timing), after the total is taken so that their work is not in it.
//  * clock_overhead_ns(): what one timed call's elapsed time contains besides
//    the body, i.e. the median of t1 - t0 over many back-to-back pairs
//    t0 = now(), t1 = now(). Calibrated once per process (thread-safe static)
//    and copied into Profile::clock_overhead_ns by an enabled Profiler. The
//    wall cost of a timed call is about twice this (two full reads).
//
// A Profiler is not thread-safe; one per planner run.

#include <chrono>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "nncd/profile/profile.hpp"

namespace nncd {

class Profiler {
 public:
  using Clock = std::chrono::steady_clock;

  explicit Profiler(bool enabled = true);
  Profiler(const Profiler&) = delete;
  Profiler& operator=(const Profiler&) = delete;

  bool enabled() const { return enabled_; }

  template <class F>
  decltype(auto) time(Primitive p, F&& body) {
    return time(p, 1, std::forward<F>(body));
  }

  template <class F>
  decltype(auto) time(Primitive p, std::uint64_t calls, F&& body) {
    profile_.count(p) += calls;
    if (!enabled_) return std::forward<F>(body)();
    // A guard records on the way out, so void bodies and exceptions work
    // and the returned value is not copied.
    struct Record {
      Profiler& self;
      Primitive p;
      Clock::time_point t0;
      ~Record() { self.profile_.time(p) += self.net_seconds(t0, Clock::now()); }
    } record{*this, p, Clock::now()};
    return std::forward<F>(body)();
  }

  void add(Primitive p, double seconds, std::uint64_t calls) {
    profile_.time(p) += seconds;
    profile_.count(p) += calls;
  }

  void start();
  void stop();

  /// f() runs at every stop(); `owner` identifies it for forget().
  void on_stop(const void* owner, std::function<void()> f);
  void forget(const void* owner);

  Profile& profile() { return profile_; }
  const Profile& profile() const { return profile_; }

  /// Elapsed seconds from t0 to t1 minus the clock overhead, >= 0.
  double net_seconds(Clock::time_point t0, Clock::time_point t1) const {
    const double s = std::chrono::duration<double>(t1 - t0).count() - overhead_s_;
    return s > 0.0 ? s : 0.0;
  }
  /// The clock overhead in seconds (0 when disabled).
  double overhead_seconds() const { return overhead_s_; }

  static double clock_overhead_ns();

 private:
  bool enabled_;
  double overhead_s_ = 0.0;
  Profile profile_;
  Clock::time_point started_{};
  bool running_ = false;
  std::vector<std::pair<const void*, std::function<void()>>> finishers_;
};

}  // namespace nncd
