#pragma once
// The closed forms of the paper's Appendix A (Table 6, Eqs. 6-14), named after
// the equations. B is the volume of a ball of radius r, S the measure of the
// sphere. Products use rho = sum_i w_i rho_i.
//
// Range of validity: a closed form for a product is right only while no
// compact factor saturates, i.e. while r / w <= pi for an SO(2) factor and
// r / w <= pi/2 for an SO(3) factor (past that the factor's ball is the whole
// factor; ball_volume() in ball_volume.hpp stays right there).
//
// A note on the paper: it calls S^2 and S^3 "not well behaved", but their
// geodesic caps do satisfy dB/dr = S (d/dr 2pi(1 - cos r) = 2pi sin r,
// d/dr pi(2r - sin 2r) = 4pi sin^2 r); the tests check it. L1 is the one
// space here that is not well behaved, and its canonical form (s(r) =
// d B(r) / S(r)) is below.

#include <cmath>
#include <numbers>
#include <vector>

namespace nncd::closed_form {

inline constexpr double kPi = std::numbers::pi;

/// Volume of the d-dimensional Euclidean unit ball, zeta_d = pi^(d/2) /
/// Gamma(d/2 + 1) (the paper's even/odd forms, in one expression).
inline double unit_ball_l2(int d) { return std::exp(0.5 * d * std::log(kPi) - std::lgamma(0.5 * d + 1.0)); }

inline double ball_l2(int d, double r) { return unit_ball_l2(d) * std::pow(r, d); }
inline double sphere_l2(int d, double r) { return d * unit_ball_l2(d) * std::pow(r, d - 1); }

/// L1: B = 2^d r^d / d!. S is the Euclidean measure of the cross-polytope's
/// boundary, 2^d sqrt(d) r^(d-1) / (d-1)! (4 sqrt 2 r for d = 2, 4 sqrt 3 r^2
/// for d = 3; Table 6 prints 2 sqrt 3 r^2, a slip: the octahedron has 8 faces
/// of area sqrt(3) r^2 / 2). S = sqrt(d) dB/dr, not dB/dr: L1 is not well
/// behaved.
inline double ball_l1(int d, double r) { return std::exp(d * std::log(2.0 * r) - std::lgamma(d + 1.0)); }
inline double sphere_l1(int d, double r) {
  return std::sqrt(static_cast<double>(d)) * std::exp(d * std::log(2.0) + (d - 1) * std::log(r) - std::lgamma(d));
}

/// The canonical representation of a space that is not well behaved:
/// s(r) = d B(r) / S(r), and B~(s), S~(s) with dB~/ds = S~. For L1, s(r) =
/// r / sqrt(d).
inline double canonical_s_l1(int d, double r) { return d * ball_l1(d, r) / sphere_l1(d, r); }
inline double canonical_ball_l1(int d, double s) { return ball_l1(d, s * std::sqrt(static_cast<double>(d))); }
inline double canonical_sphere_l1(int d, double s) { return sphere_l1(d, s * std::sqrt(static_cast<double>(d))); }

/// Unit spheres with the geodesic metric (S^1 = SO(2); S^3 with acos|q1.q2|
/// is SO(3)), valid up to the extent (pi, pi, pi/2).
inline double ball_s1(double r) { return 2.0 * r; }
inline double sphere_s1(double) { return 2.0; }
inline double ball_s2(double r) { return 2.0 * kPi * (1.0 - std::cos(r)); }
inline double sphere_s2(double r) { return 2.0 * kPi * std::sin(r); }
inline double ball_s3(double r) { return kPi * (2.0 * r - std::sin(2.0 * r)); }
inline double sphere_s3(double r) { return 4.0 * kPi * std::sin(r) * std::sin(r); }

/// Eq. 6: SE(3) = R^3 x SO(3), weights w1 (translation), w2 (rotation);
/// valid for r <= w2 pi / 2.
inline double ball_se3(double w1, double w2, double r) {
  return kPi * kPi / 3.0 / (w1 * w1 * w1 * w2) *
         (2.0 * std::pow(r, 4) - 6.0 * w2 * w2 * r * r + 3.0 * std::pow(w2, 4) -
          3.0 * std::pow(w2, 4) * std::cos(2.0 * r / w2));
}

/// Eq. 7: SE(2) = R^2 x S^1; valid for r <= w2 pi.
inline double ball_se2(double w1, double w2, double r) { return 2.0 * kPi / 3.0 / (w1 * w1 * w2) * r * r * r; }

/// Eqs. 8, 9: the torus T(d) with one weight per angle; valid for r <= pi
/// min_i w_i.
inline double ball_torus(const std::vector<double>& w, double r) {
  const int d = static_cast<int>(w.size());
  double value = std::exp(d * std::log(2.0 * r) - std::lgamma(d + 1.0));
  for (double wi : w) value /= wi;
  return value;
}

/// Sec. 5.2: S^1 x SE(2) with weights w2 (the S^1), w3, w4 (the SE(2)).
inline double ball_s1_x_se2(double w2, double w3, double w4, double r) {
  return kPi / 3.0 / (w2 * w3 * w3 * w4) * std::pow(r, 4);
}

/// Sec. 5.2: SE(2) x SE(2), weights w1..w4 in state order.
inline double ball_se2_x_se2(double w1, double w2, double w3, double w4, double r) {
  return kPi * kPi / 45.0 / (w1 * w1 * w2 * w3 * w3 * w4) * std::pow(r, 6);
}

/// Eqs. 10, 11: L2(d) x L2(d) for d = 2, 3.
inline double ball_l2_x_l2(int d, double w1, double w2, double r) {
  if (d == 2) return kPi * kPi / 6.0 / (w1 * w1 * w2 * w2) * std::pow(r, 4);
  return 4.0 * kPi * kPi / 45.0 / std::pow(w1 * w2, 3) * std::pow(r, 6);
}

/// Eqs. 12, 13: (L2(d))^m for d = 2, 3, one weight per robot, with the
/// paper's recurrences for C_m.
inline double ball_l2_power(int d, const std::vector<double>& w, double r) {
  const int m = static_cast<int>(w.size());
  double c = d == 2 ? 1.0 : 4.0 / 3.0;
  for (int k = 2; k <= m; ++k)
    c *= d == 2 ? 1.0 / (k * (2.0 * k - 1.0)) : 8.0 / (3.0 * k * (3.0 * k - 1.0) * (3.0 * k - 2.0));
  double value = c * std::pow(kPi, m) * std::pow(r, d * m);
  for (double wi : w) value /= std::pow(wi, d);
  return value;
}

/// Eq. 14: (SE(2))^m, weights (w_{2i-1}, w_{2i}) per robot in `w`, 2m long;
/// valid while r <= pi min_i w_{2i}.
inline double ball_se2_power(const std::vector<double>& w, double r) {
  const int m = static_cast<int>(w.size()) / 2;
  double c = 2.0 / 3.0;
  for (int k = 2; k <= m; ++k) c *= 4.0 / (3.0 * k * (3.0 * k - 1.0) * (3.0 * k - 2.0));
  double value = c * std::pow(kPi, m) * std::pow(r, 3 * m);
  for (int i = 0; i < m; ++i) value /= w[2 * i] * w[2 * i] * w[2 * i + 1];
  return value;
}

}  // namespace nncd::closed_form
