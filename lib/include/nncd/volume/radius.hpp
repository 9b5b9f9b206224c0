#pragma once
// Connection radii and neighbour counts of asymptotically optimal planners.
//
//   r_n = 2 eta (mu(X_free) / zeta_d)^(1/d) (1/d)^(1/d) (log n / n)^(1/d)   (Eq. 1)
//   k_n = e (1 + 1/d) log n
//
// and the Sec. 5.3 heuristic, generalised from two factors to any product:
// while r_n exceeds the smallest weighted extent w_i * extent_i among the
// factors (a ball of radius r_n then holds that whole factor, and the
// "effective dimension" is lower), project off that factor (and any factor
// tied with it) and use the critical radius of what remains; repeat until the
// smallest remaining factor holds r_n or only one extent is left. Extents are
// those of the state space: a Euclidean factor's box diagonal, pi for SO(2),
// pi/2 for SO(3). The free fraction mu(X_free) / mu(X) is kept across
// projections.

#include <string>
#include <vector>

#include "nncd/space/atom.hpp"
#include "nncd/space/space.hpp"

namespace nncd {

/// Eq. 1 for dimension d, free measure mu, unit-ball volume zeta, n >= 1.
double radius_rn(int d, double free_measure, double zeta, double eta, double n);

/// e (1 + 1/d) log n, and the smallest whole k at least that large.
double k_n_real(int d, double n);
long long k_n(int d, double n);

struct ConnectionRadius {
  int dimension = 0;
  double unit_ball_volume = 0.0;
  double measure = 0.0;  // mu(X_free) used in Eq. 1
  double r_n = 0.0;
  // Sec. 5.3, when some factor saturates:
  bool heuristic_applies = false;
  double heuristic_r_n = 0.0;
  std::vector<Atom> effective_atoms;  // the factors kept, offsets as in the full state
  std::string effective_space;        // their spec, e.g. "R3:1"
  // Eq. 1's ingredients in the projection (heuristic_r_n is radius_rn() of
  // these), so that a planner can recompute the projected radius as n grows.
  int effective_dimension = 0;
  double effective_measure = 0.0;           // free fraction x mu(X1)
  double effective_unit_ball_volume = 0.0;  // zeta of X1
};

/// Everything Eq. 1 and Sec. 5.3 say for `atoms`, n samples and eta.
/// free_measure < 0 means "the whole space" (mu of every atom multiplied).
ConnectionRadius connection_radius(const std::vector<Atom>& atoms, double n, double eta, double free_measure = -1.0);

/// mu(X_free) estimated as mu(X) times the fraction of `samples` uniform
/// states that `valid` accepts.
template <Space S, class Valid>
double estimate_free_measure(const S& space, Valid&& valid, int samples, Rng& rng) {
  std::vector<double> state(space.state_size());
  int free = 0;
  for (int i = 0; i < samples; ++i) {
    space.sample(rng, state.data());
    if (valid(static_cast<const double*>(state.data()))) ++free;
  }
  return space.measure() * free / samples;
}

}  // namespace nncd
