#pragma once
// What each robot sweeps along one motion: the margin that makes that
// motion's discrete check sound (paper Sec. 4.4; docs/DESIGN.md, "Local
// planner").
//
// Along a -> b the spaces interpolate every robot's pose geodesically: the
// translation linearly, the rotation at constant angular speed along the
// shorter arc (SO(2) the shorter way round, SO(3) slerp on the shorter
// quaternion arc). Between parameters s and s' a point of robot i at most
// R_i from its reference point then moves at most
//   |s - s'| (|t_b - t_a| + R_i phi_i),
// phi_i the angle of the rotation from a to b (a turn by phi moves it by
// 2 R sin(phi / 2) <= R phi). Checked at n equal segments, robot i sweeps at
// most w_i = (|t_b - t_a| + R_i phi_i) / n per segment, and the local planner
// (local/discrete_motion.hpp) checks
//  - the interior states next to an end at margin w_i: each covers the whole
//    segment to that end, since the ends are checked as plain states (a
//    vertex being valid says nothing about its neighbourhood);
//  - the other interior states at w_i / 2: every state of a segment is
//    within half of it of one of its two checked ends;
//  - b at the checker's own margin, or at w_i when n = 1 (no interior state).
// Robots i and j are apart by w_i + w_j, each moving by at most its own.
// A motion that only translates pays nothing for rotation, a short one
// little: the metric's worst case (local/inflation.hpp) assumes every
// segment may be a full turn at the largest radius.

#include <algorithm>
#include <utility>
#include <vector>

#include "nncd/collision/scene.hpp"

namespace nncd {

class MotionSweep {
 public:
  /// The robots of a rigid-body scene, each with its radius about its
  /// reference point (its rotation centre), in the scene's state layout.
  static MotionSweep of_scene(const Scene& scene);
  /// One point robot in R^dimension (the hypercube): it sweeps the
  /// Euclidean distance.
  static MotionSweep of_point(int dimension);

  int robot_count() const { return static_cast<int>(radii_.size()); }

  /// out[i]: the most any point of robot i moves along one of the n equal
  /// segments of a -> b (n >= 1).
  void segment_sweep(const double* a, const double* b, int n, double* out) const;

 private:
  enum class Layout { kPlanar, kSpatial, kPoint };
  Layout layout_ = Layout::kPoint;
  int dimension_ = 0;          // kPoint: coordinates of the point
  std::vector<double> radii_;  // per robot
};

/// The rule above, applied motion by motion: the margins of each checked
/// state, set on the checker only when they change. nncd's local planner
/// and its OMPL motion validator (ompl/collision_checker.hpp) both check
/// through it. Per motion: begin(), then apply() before each state, then
/// apply(checker, 0.0) to put the checker's own margin back.
class MotionMargins {
 public:
  explicit MotionMargins(MotionSweep sweep)
      : sweep_(std::move(sweep)), widths_(static_cast<std::size_t>(sweep_.robot_count())), margins_(widths_.size()) {}

  /// The factor of interior state j of n: next to an end it covers the
  /// whole segment to that end, elsewhere half of each.
  static double interior_factor(int j, int n) { return j == 1 || j == n - 1 ? 1.0 : 0.5; }
  /// The factor of the motion's end b: the checker's own margin (0), or the
  /// whole motion when it is one segment.
  static double end_factor(int n) { return n == 1 ? 1.0 : 0.0; }

  /// What each robot sweeps per segment of a -> b, checked at n segments.
  void begin(const double* a, const double* b, int n) {
    if (n >= 1) sweep_.segment_sweep(a, b, n, widths_.data());
  }

  /// factor x each robot's sweep on `checker` (0: its own margin); the
  /// largest margin set goes into `largest`.
  template <class C>
  void apply(C& checker, double factor, double& largest) {
    if (factor == factor_) return;
    factor_ = factor;
    if (factor == 0.0) {
      checker.set_robot_margins(nullptr);
      return;
    }
    for (std::size_t i = 0; i < widths_.size(); ++i) {
      margins_[i] = factor * widths_[i];
      largest = std::max(largest, margins_[i]);
    }
    checker.set_robot_margins(margins_.data());
  }

  /// Whether margins other than the checker's own are set.
  bool applied() const { return factor_ != 0.0; }

 private:
  MotionSweep sweep_;
  std::vector<double> widths_;   // per robot: what it sweeps per segment of this motion
  std::vector<double> margins_;  // per robot: the margin set on the checker
  double factor_ = 0.0;          // the margins' factor now (0: the checker's own)
};

}  // namespace nncd
