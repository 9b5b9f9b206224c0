#pragma once
// The volume of a ball of radius r in any nncd C-space: the generic evaluator
// of the paper's Lemma 4 for a weighted p = 1 product of any atoms, right for
// every r, including past the extent of a compact factor (SO(2) past pi,
// SO(3) past pi/2), where that factor's ball is the whole factor.
//
// How: Lemma 4 is a convolution. With rho = sum_i w_i rho_i, the ball volume
// is the measure of { sum_i w_i rho_i <= r }, and each atom contributes the
// law of its own weighted distance, with density dB_i/drho (which is the
// sphere measure S_i exactly when the atom is well behaved; using dB/drho is
// what keeps L1 right).
//  * Euclidean atoms have power laws B_i = c_i r^d_i; a product of them is
//    again a power law C r^D, folded in closed form through Beta integrals.
//  * Compact atoms have densities on [0, w_i extent_i] (2/w for SO(2),
//    4 pi sin^2(rho/w)/w for SO(3)); their sum's density is computed by
//    numerical convolution on piecewise Chebyshev interpolants split at every
//    kink, so the result is accurate to ~1e-12 relative.
//  * Finally B(r) = int_0^min(r, T) g(t) C (r - t)^D dt, or the law's CDF
//    when there is no Euclidean atom.
// Euclidean boxes are ignored, as in the paper (Assumption 5): the volume is
// that of the ball in R^d, not of its intersection with the box.

#include <vector>

#include "nncd/space/atom.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

/// B_X(r) for the product of `atoms`; r >= 0.
double ball_volume(const std::vector<Atom>& atoms, double r);

/// B_X(r) for several radii at once (the convolution is done once).
std::vector<double> ball_volumes(const std::vector<Atom>& atoms, const std::vector<double>& radii);

/// zeta of Eq. 1: the volume of the unit ball, B_X(1).
inline double unit_ball_volume(const std::vector<Atom>& atoms) { return ball_volume(atoms, 1.0); }

template <Space S>
double ball_volume(const S& space, double r) {
  return ball_volume(space.atoms(), r);
}

}  // namespace nncd
