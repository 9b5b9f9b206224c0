#pragma once
// SO(3): a unit quaternion stored (qx, qy, qz, qw). The distance is
// acos|q1.q2|, half the angle of the relative rotation, so q and -q are one
// rotation (the double cover of S^3). This is OMPL's SO3StateSpace metric.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "nncd/space/box_gaps.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

class SO3 {
 public:
  static constexpr int kStaticSize = 4;

  int dimension() const { return 3; }
  int state_size() const { return 4; }

  static double dot(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]; }

  double distance(const double* a, const double* b) const { return std::acos(std::min(1.0, std::abs(dot(a, b)))); }

  /// Past the bound without the acos where the chord shows it: acos(x) >=
  /// sqrt(2 (1 - x)) (2 sin(theta / 2) <= theta), and 1 - x is exact for x
  /// in [0.5, 1]. The factor 1 + 1e-9 on the squared bound keeps every
  /// distance within the bound (up to acos's rounding) on the exact path.
  double distance_within(const double* a, const double* b, double bound) const {
    const double x = std::min(1.0, std::abs(dot(a, b)));
    if (2.0 * (1.0 - x) > bound * bound * (1.0 + 1e-9)) return std::numeric_limits<double>::infinity();
    return std::acos(x);
  }

  /// Slerp along the shorter arc: b is replaced by -b when q.b < 0, so the
  /// path never takes the long way round the double cover.
  void interpolate(const double* a, const double* b, double t, double* out) const {
    double cosine = dot(a, b);
    const double sign = cosine < 0.0 ? -1.0 : 1.0;
    cosine = std::min(1.0, std::abs(cosine));
    double wa, wb;
    if (cosine > 1.0 - 1e-12) {  // nearly equal: lerp, then renormalise
      wa = 1.0 - t;
      wb = t;
    } else {
      const double theta = std::acos(cosine);
      const double inv_sin = 1.0 / std::sin(theta);
      wa = std::sin((1.0 - t) * theta) * inv_sin;
      wb = std::sin(t * theta) * inv_sin;
    }
    wb *= sign;
    double norm = 0.0;
    for (int i = 0; i < 4; ++i) {
      out[i] = wa * a[i] + wb * b[i];
      norm += out[i] * out[i];
    }
    norm = 1.0 / std::sqrt(norm);
    for (int i = 0; i < 4; ++i) out[i] *= norm;
  }

  /// Uniform over rotations (Shoemake, "Uniform random rotations", 1992).
  void sample(Rng& rng, double* out) const {
    const double u1 = rng.uniform01();
    const double u2 = 2.0 * std::numbers::pi * rng.uniform01();
    const double u3 = 2.0 * std::numbers::pi * rng.uniform01();
    const double s1 = std::sqrt(1.0 - u1), s2 = std::sqrt(u1);
    out[0] = s1 * std::sin(u2);
    out[1] = s1 * std::cos(u2);
    out[2] = s2 * std::sin(u3);
    out[3] = s2 * std::cos(u3);
  }

  /// Lower bound of the distance from q to any unit quaternion p in the box
  /// [lo, hi] of R^4. For unit vectors the arc is 2 asin(|q - p| / 2), and
  /// acos|q.p| is the shorter of the arcs to p and to -p, so the Euclidean
  /// distances from q and from -q to the box bound it from below.
  double box_lower_bound(const double* q, const double* lo, const double* hi) const {
    return chord_to_arc(std::sqrt(box_lower_key(q, lo, hi)));
  }

  /// box_lower_bound before its asin: the squared chord from q or -q to the
  /// box. A tree compares it with lower_key_limit(bound) and so takes no
  /// asin per node. The gaps are taken two coordinates at a time, without
  /// branches (box_gaps.hpp).
  [[gnu::always_inline]] double box_lower_key(const double* q, const double* lo, const double* hi) const {
    double p[4], m[4];
    box_gaps::gaps<1>(q, lo, hi, 4, p);
    box_gaps::gaps<-1>(q, lo, hi, 4, m);
    double plus = 0.0, minus = 0.0;
    for (int i = 0; i < 4; ++i) {
      plus += p[i] * p[i];
      minus += m[i] * m[i];
    }
    return std::min(plus, minus);
  }

  /// The largest key whose exact arc bound, 2 asin(c / 2) - slack, is at
  /// most `bound`: that holds <=> c <= 2 sin((b + slack) / 2) while the
  /// half-angle is below pi / 2; beyond it no box is ever past the bound.
  /// (box_lower_bound's series is looser, so the key prunes at least as much.)
  static double lower_key_limit(double bound) {
    const double half = 0.5 * (bound + kAcosSlack);
    if (!(half < std::numbers::pi / 2.0)) return std::numeric_limits<double>::infinity();
    const double chord = 2.0 * std::sin(half);
    return chord * chord;
  }

  /// Lower bound between two boxes of quaternions: the same argument, with
  /// box 2 and its mirror -box 2.
  double box_box_lower_bound(const double* lo1, const double* hi1, const double* lo2, const double* hi2) const {
    double plus = 0.0, minus = 0.0;
    for (int i = 0; i < 4; ++i) {
      plus += square(std::max({0.0, lo2[i] - hi1[i], lo1[i] - hi2[i]}));
      minus += square(std::max({0.0, -hi2[i] - hi1[i], lo1[i] + lo2[i]}));
    }
    return chord_to_arc(std::sqrt(std::min(plus, minus)));
  }

  /// The representative with qw >= 0: half the spread for trees, same rotation.
  void canonicalize(double* x) const {
    if (x[3] < 0.0)
      for (int i = 0; i < 4; ++i) x[i] = -x[i];
  }

  double extent() const { return std::numbers::pi / 2.0; }
  double measure() const { return std::numbers::pi * std::numbers::pi; }
  std::vector<Atom> atoms() const { return {Atom{AtomKind::kSO3, 3, 1.0, 0, {}, {}}}; }

 private:
  static double square(double x) { return x * x; }
  // acos|q.p| loses digits near 1: a dot product rounded by ~1e-16 moves the
  // computed distance by up to ~2e-8. Bounds give that much away, so that no
  // tree ever prunes a state whose *computed* distance would have won.
  static constexpr double kAcosSlack = 5e-8;
  // 2 asin(chord / 2) from below by its series cut after x^5 (every term of
  // asin's series is positive): within 0.1% up to a chord of 1, and no libm
  // call in the trees' per-node bounds of product spaces.
  static double chord_to_arc(double chord) {
    const double x = std::min(1.0, 0.5 * chord), x2 = x * x;
    return std::max(0.0, 2.0 * x * (1.0 + x2 * (1.0 / 6.0 + x2 * (3.0 / 40.0))) - kAcosSlack);
  }
};

}  // namespace nncd
