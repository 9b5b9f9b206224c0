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

}  // namespace nncd
