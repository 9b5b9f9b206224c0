#pragma once
// valid(state) of the hypercube scenario (paper Sec. 6): a point robot in
// [0,1]^d and one axis-aligned obstacle [lower, upper]^d. A state is d
// doubles, the point's coordinates.
//
//  - Bounds: a point outside the closed unit cube (or with a NaN
//    coordinate) is invalid and counted in out_of_bounds.
//  - The obstacle is closed: a point on its boundary is in collision.
//  - Margin (inflation) is exact: the point is in collision when its
//    Euclidean distance to the obstacle is <= margin (compared squared, so
//    no square root per call; each axis' distance is one rounded
//    subtraction, nothing else is approximated).
//
// O(d) with no data-dependent branch in the loop: this is the primitive the
// hypercube experiments time one call at a time, so valid() lives here, and
// templated callers holding a HypercubeChecker get it inlined (final class).

#include <cmath>
#include <string>

#include "nncd/collision/checker.hpp"

namespace nncd {

/// The hypercube scenario's world: a point robot in [0,1]^d and one
/// axis-aligned obstacle [lower, upper]^d centred in it.
struct HypercubeWorld {
  int dimension = 2;
  double lower = 0.25, upper = 0.75;
};

class HypercubeChecker final : public Checker {
 public:
  /// Throws InputError unless dimension >= 1, lower <= upper (both finite)
  /// and the margin is finite and >= 0.
  explicit HypercubeChecker(const HypercubeWorld& world, const CheckerOptions& options = {});

  std::string name() const override { return "hypercube"; }
  int state_size() const override { return dimension_; }

  bool valid(const double* state) override {
    ++stats_.calls;
    bool inside = true;
    double dist2 = 0.0;
    for (int i = 0; i < dimension_; ++i) {
      const double x = state[i];
      inside &= (x >= 0.0) & (x <= 1.0);  // NaN compares false: out
      // Distance to [lower, upper] along this axis, 0 inside:
      // max(0, g) as (g + |g|) / 2, exact and branch-free (compilers turn
      // a max feeding a product into a branch, mispredicted half the time).
      const double below = lower_ - x, above = x - upper_;
      const double g = below > above ? below : above;
      const double gap = 0.5 * (g + std::abs(g));
      dist2 += gap * gap;
    }
    if (!inside) {
      ++stats_.out_of_bounds;
      ++stats_.invalid;
      return false;
    }
    ++stats_.narrow_phase;
    const bool free = dist2 > margin2_;
    stats_.invalid += !free;
    return free;
  }

  /// The point robot's margin (one robot).
  bool takes_robot_margins() const override { return true; }
  void set_robot_margins(const double* margins) override {
    const double m = margins ? margins[0] : margin_;
    margin2_ = m * m;
  }

  const HypercubeWorld& world() const { return world_; }

 private:
  HypercubeWorld world_;
  int dimension_;
  double lower_, upper_;
  double margin_ = 0.0;  // the construction margin
  double margin2_;       // the margin now, squared
};

}  // namespace nncd
