#pragma once
// A wall-clock budget for a planner run (PlannerOptions::time_limit_s).
// Planners poll passed() between units of work (a batch of samples, one
// vertex's connections), never inside a primitive.

#include <chrono>

namespace nncd {

class Deadline {
 public:
  /// seconds <= 0: no limit.
  explicit Deadline(double seconds)
      : limited_(seconds > 0), end_(std::chrono::steady_clock::now() + to_duration(seconds)) {}

  bool passed() const { return limited_ && std::chrono::steady_clock::now() >= end_; }

 private:
  static std::chrono::steady_clock::duration to_duration(double seconds) {
    // Clamp so that "a very long limit" does not overflow the clock.
    const double s = seconds > 0 ? (seconds < 1e9 ? seconds : 1e9) : 0.0;
    return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
  }

  bool limited_;
  std::chrono::steady_clock::time_point end_;
};

}  // namespace nncd
