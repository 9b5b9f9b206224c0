#pragma once
// SO(2): one angle in [-pi, pi); the distance wraps across the seam at +-pi.
// States must be in that range (distance() assumes it, as OMPL's does after
// enforceBounds): wrap_angle() puts any angle there, and every reader of
// nncd (CSV states, problem files) applies it.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "nncd/space/space.hpp"

namespace nncd {

/// Wraps any finite angle into [-pi, pi).
inline double wrap_angle(double angle) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (angle >= -std::numbers::pi && angle < std::numbers::pi) return angle;
  double wrapped = std::fmod(angle + std::numbers::pi, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  wrapped -= std::numbers::pi;
  return wrapped >= std::numbers::pi ? -std::numbers::pi : wrapped;
}

class SO2 {
 public:
  static constexpr int kStaticSize = 1;

  int dimension() const { return 1; }
  int state_size() const { return 1; }

  double distance(const double* a, const double* b) const {
    const double diff = std::abs(a[0] - b[0]);
    return diff > std::numbers::pi ? 2.0 * std::numbers::pi - diff : diff;
  }

  double distance_within(const double* a, const double* b, double) const { return distance(a, b); }

  /// Along the shorter way round; exactly antipodal angles turn positively.
  void interpolate(const double* a, const double* b, double t, double* out) const {
    double diff = b[0] - a[0];
    if (diff > std::numbers::pi)
      diff -= 2.0 * std::numbers::pi;
    else if (diff <= -std::numbers::pi)
      diff += 2.0 * std::numbers::pi;
    out[0] = wrap_angle(a[0] + t * diff);
  }

  void sample(Rng& rng, double* out) const { out[0] = rng.uniform(-std::numbers::pi, std::numbers::pi); }

  /// Lower bound of the distance from q to any angle in [lo, hi] (an arc
  /// that does not cross the seam, since angles live in [-pi, pi)).
  double box_lower_bound(const double* q, const double* lo, const double* hi) const {
    if (q[0] >= lo[0] && q[0] <= hi[0]) return 0.0;
    return std::min(distance(q, lo), distance(q, hi));
  }

  /// Lower bound of the distance between two arcs: 0 if they meet, else the
  /// nearest pair of end points.
  double box_box_lower_bound(const double* lo1, const double* hi1, const double* lo2, const double* hi2) const {
    if (lo1[0] <= hi2[0] && lo2[0] <= hi1[0]) return 0.0;
    return std::min({distance(lo1, lo2), distance(lo1, hi2), distance(hi1, lo2), distance(hi1, hi2)});
  }

  void canonicalize(double* x) const { x[0] = wrap_angle(x[0]); }

  double extent() const { return std::numbers::pi; }
  double measure() const { return 2.0 * std::numbers::pi; }
  std::vector<Atom> atoms() const { return {Atom{AtomKind::kSO2, 1, 1.0, 0, {}, {}}}; }
};

}  // namespace nncd
