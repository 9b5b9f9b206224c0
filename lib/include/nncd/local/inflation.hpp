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

/// The margin that makes motions checked at a resolution `fraction` safe
/// when, as OMPL does, every atom of the space gets its own count of
/// segments (local/discrete_motion.hpp). Every state between two checked
/// ones is then within half a segment of one in each atom: its translation
/// within fraction x translation_extent / 2 (the largest Euclidean atom's
/// extent), its rotation within fraction x pi / 2 (SO(2), distance the
/// angle) or fraction x pi / 4 (SO(3), distance half the angle), which moves
/// a point at radius R by at most R times the angle: so
/// fraction / 2 x (translation_extent + pi R), R the largest robot radius.
/// Far below the metric's worst case (inflation_margin) in a large
/// workspace, where a step of the weighted sum may be all rotation.
double resolution_inflation_margin(const Scene& scene, double fraction, double translation_extent);

}  // namespace nncd
