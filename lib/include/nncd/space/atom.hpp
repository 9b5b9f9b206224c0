#pragma once
// Every nncd C-space is a weighted p = 1 sum (the paper's Eq. 4, OMPL's
// compound-space convention) of a few kinds of *atoms*: a Euclidean block with
// the L2 or the L1 norm, an SO(2) angle, an SO(3) rotation. The flat list of
// atoms is the one description of a space that the volume module, the runtime
// CompoundSpace and the spec printer share; the typed spaces produce it.

#include <numbers>
#include <string>
#include <vector>

namespace nncd {

enum class AtomKind { kEuclideanL2, kEuclideanL1, kSO2, kSO3 };

struct Atom {
  AtomKind kind = AtomKind::kEuclideanL2;
  int dim = 1;          // manifold dimension: d for R^d, 1 for SO(2), 3 for SO(3)
  double weight = 1.0;  // w_i of rho = sum_i w_i rho_i
  int offset = 0;       // index of the atom's first double in the state
  // Bounds of a Euclidean atom (empty for SO(2), SO(3)).
  std::vector<double> lower, upper;

  /// Doubles per state: SO(3) stores a unit quaternion (qx, qy, qz, qw).
  int state_size() const { return kind == AtomKind::kSO3 ? 4 : dim; }

  /// True for the compact atoms whose balls saturate (SO(2) past pi, SO(3)
  /// past pi/2). A Euclidean atom is bounded only by its box, which the ball
  /// volume ignores (the paper's Assumption 5).
  bool compact() const { return kind == AtomKind::kSO2 || kind == AtomKind::kSO3; }

  /// Largest unweighted distance between two states of the atom.
  double extent() const;

  /// Lebesgue measure of the atom: its box for R^d, 2 pi for SO(2), pi^2 for
  /// SO(3) (the volume B_SO3(pi/2) under the metric acos|q1.q2|).
  double measure() const;

  /// The spec of this atom alone, with its weight, e.g. "R3:1", "SO2:0.5".
  std::string spec() const;
};

/// Dimension (sum of atom dimensions) and state size of a list of atoms.
int dimension_of(const std::vector<Atom>& atoms);
int state_size_of(const std::vector<Atom>& atoms);

/// Appends `atoms` after those already in `out` (their offsets shifted past
/// the state of `out`), with weights multiplied by `scale`: how products nest.
void append_atoms(std::vector<Atom>& out, const std::vector<Atom>& atoms, double scale);

}  // namespace nncd
