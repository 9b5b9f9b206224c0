#pragma once
// The contract every C-space type satisfies. A state is a fixed-length run of
// doubles in contiguous storage; hot loops are templates over a Space type so
// that distance() inlines (no virtual call or std::function per distance).

#include <concepts>
#include <vector>

#include "nncd/core/rng.hpp"
#include "nncd/space/atom.hpp"

namespace nncd {

template <class S>
concept Space = requires(const S& s, const double* a, double* out, Rng& rng, double t) {
  { s.dimension() } -> std::convertible_to<int>;   // manifold dimension d
  { s.state_size() } -> std::convertible_to<int>;  // doubles per state
  { s.distance(a, a) } -> std::convertible_to<double>;
  { s.distance_within(a, a, t) } -> std::convertible_to<double>;  // see share_of()
  s.interpolate(a, a, t, out);                                    // geodesic: distance(a, out) = t distance(a, b)
  s.sample(rng, out);                                             // uniform over the space (its box for R^d)
  { s.extent() } -> std::convertible_to<double>;                  // largest distance
  { s.measure() } -> std::convertible_to<double>;                 // Lebesgue measure
  { s.atoms() } -> std::convertible_to<std::vector<Atom>>;
};

/// What trees need besides: lower bounds of the distance from a state to
/// any state whose coordinates lie in a box [lo, hi] (state_size() doubles
/// each), and between two boxes; and canonicalize(x), which replaces a state
/// by the representative trees store (SO(3): qw >= 0; SO(2): wrapped). The
/// bounds must never exceed a distance that distance() would compute.
template <class S>
concept BoxBoundedSpace = Space<S> && requires(const S& s, const double* a, double* out) {
  { s.box_lower_bound(a, a, a) } -> std::convertible_to<double>;
  { s.box_box_lower_bound(a, a, a, a) } -> std::convertible_to<double>;
  s.canonicalize(out);
};

/// distance_within(a, b, bound), which every space also has, returns
/// exactly distance(a, b) when that is <= bound, and otherwise any value
/// > bound, computed sooner (sums stop early). Products call their parts
/// with share_of() the bound: a part that answers above its share means the
/// whole is beyond the bound (reported as +infinity); the margin keeps exact
/// ties exact under rounding.
inline double share_of(double bound, double partial, double weight) {
  // The rounding of bound - partial is relative to the bound, not to the
  // share (a part worth 1e-8 next to a partial of 0.8), hence the inner margin.
  return (bound * (1.0 + 1e-12) - partial) / weight * (1.0 + 1e-12) + 1e-300;
}

/// Marker for "dimension known only at run time".
inline constexpr int kDynamic = -1;

}  // namespace nncd
