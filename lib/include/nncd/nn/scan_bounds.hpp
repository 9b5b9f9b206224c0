#pragma once
// Lower bounds of the distances from a query to many states at once, for
// linear scans (docs/DESIGN.md, "Vector scans").
//
// A scan that calls distance() state by state spends most of its time on a
// square root, a division (the share of a product's bound) and, on SO(3),
// an acos, one state at a time. ScanBounds keeps its states by coordinate
// (one contiguous column per double of the state), so one pass of vector
// arithmetic per atom gives a lower bound for every state:
//   - a Euclidean atom (L2 or L1): its distance;
//   - SO(2): its distance;
//   - SO(3): the chord sqrt(2 (1 - |q1.q2|)) = 2 sin(theta / 2) <= theta,
//     no acos;
// weighted and summed as the space sums its atoms (atom.hpp); in a space of
// one L2 atom (R^d), the squared distance instead, so that the pass takes no
// square root (its keys are then in squared units, and limit() squares the
// bound they are held against). The scan then computes the exact distance
// only for states whose key does not already put them past the best so far
// or the radius (key > limit(bound)), and in the same order as before, so
// its answers are the plain scan's, ties included.
//
// The kernels are compiled for baseline x86-64 and for AVX2, picked at run
// time (GCC's target_clones), since Debian builds for the baseline.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "nncd/space/atom.hpp"

namespace nncd {

class ScanBounds {
 public:
  ScanBounds() = default;
  explicit ScanBounds(std::vector<Atom> atoms);

  /// Appends a state (state_size() doubles).
  void push_back(const double* state);
  /// Removes entry `slot` by moving the last entry into it (as LinearIndex
  /// and bucket_swap_remove() do, so the orders stay the same).
  void swap_remove(std::size_t slot);
  void clear();
  std::size_t size() const { return size_; }

  /// States a chunk: a scan bounds a chunk, then visits it, so the bounds
  /// stay in L1 (and on the stack).
  static constexpr std::size_t kChunk = 64;
  static_assert(kChunk <= 64, "at_most() returns a chunk as the bits of one word");

  /// out[j], the key of a lower bound of distance(q, state start + j), for
  /// j < n <= kChunk: the bound itself, or its square in a space of one L2
  /// atom. Up to rounding: compare with limit(), never with a distance.
  void chunk_bounds(const double* q, std::size_t start, std::size_t n, double* out) const;
  /// Bit j set where keys[j] <= limit, for j < n <= kChunk: the states of a
  /// chunk that a scan must look at, found without a branch per state.
  static std::uint64_t at_most(const double* keys, std::size_t n, double limit);
  /// The keys of every state, out[j] for state j.
  void lower_bounds(const double* q, double* out) const;
  /// The lower bound a key stands for.
  double bound_of(double key) const { return squared_ ? std::sqrt(key) : key; }

  /// The key above which a state is surely farther than `bound`: with a
  /// margin for the different rounding of the bound and of the distance
  /// (relative, and absolute for SO(3)'s chord near 0). A scan whose bound
  /// is unchanged compares keys with it alone.
  double limit(double bound) const {
    return (squared_ ? bound * bound * (1.0 + 2e-9) : bound * (1.0 + 1e-9)) + absolute_slack_;
  }

 private:
  std::vector<Atom> atoms_;
  bool squared_ = false;
  std::size_t size_ = 0;
  std::vector<std::vector<double>> columns_;  // [coordinate][state]
  double absolute_slack_ = 1e-300;
};

}  // namespace nncd
