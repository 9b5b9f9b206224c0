#pragma once
// How much to inflate the robots so that a discretised motion is safe
// (paper Sec. 4.4, LaValle's Planning Algorithms 5.3.4). Between two checked
// states of a motion every state is within half a segment (in C-space
// distance) of a checked one; a robot point moves at most L times the
// C-space distance, so a margin of L * segment / 2 around every robot (and
// 2 x that between robots) makes the continuous motion collision free when
// every checked state is.

#include "nncd/collision/scene.hpp"

namespace nncd {

/// L: the largest displacement of any robot point per unit of C-space
/// distance, for the scene's space with these weights (SE(2)^k / SE(3)^k:
/// translation weight, rotation weight, and the weight of the power, as in
/// the space spec "SE3:wt,wr^k"). SO(3) distance is acos|q1.q2|, half the
/// rotation angle, so a point at radius R moves up to 2 R per unit of it.
double displacement_per_distance(const Scene& scene, double translation_weight, double rotation_weight,
                                 double power_weight = 1.0);

/// The margin that makes motions checked at `segment_length` safe.
inline double inflation_margin(double displacement_per_distance, double segment_length) {
  return 0.5 * displacement_per_distance * segment_length;
}

}  // namespace nncd
