#pragma once
// The inflation that makes a Problem's discrete local planner safe (paper
// Sec. 4.4, used by its Fig. 8): per motion, from what it sweeps
// (problem_motion_sweep), or one margin for every motion. Under a resolution, where the LP divides
// each atom of the space at its own resolution (as OMPL), the margin of
// resolution_inflation_margin(); under a STEP, L * STEP / 2 with L the
// largest displacement of a robot point per unit of C-space distance in the
// space with_problem_space() plans in. Header-only over local/inflation.hpp:
// link nncd::local.

#include <algorithm>
#include <type_traits>

#include "nncd/core/error.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/local/inflation.hpp"
#include "nncd/local/motion_sweep.hpp"
#include "nncd/scenario/problem_space.hpp"

namespace nncd {

/// The margin for `problem` checked at `spacing` (a resolution is a fraction
/// of the extent of the problem's space). The hypercube's point robot moves
/// exactly the (L2) C-space distance, L = 1; rigid robots take the weights of
/// the typed space (SE(2): 1 and 0.5, SE(3): 1 and 1, as OMPL's defaults).
inline double problem_inflation_margin(const Problem& problem, const MotionSpacing& spacing) {
  if (!problem.scene && !problem.hypercube)
    throw InputError("problem '" + problem.name + "' has no geometry to inflate");
  return with_problem_space(problem, [&](const auto& space) {
    using S = std::decay_t<decltype(space)>;
    double l = 1.0;
    if constexpr (!std::is_same_v<S, RealVector>) {
      if (spacing.mode == MotionSpacing::Mode::kResolution) {
        double translation_extent = 0.0;
        for (const Atom& atom : space.atoms())
          if (!atom.compact()) translation_extent = std::max(translation_extent, atom.extent());
        return resolution_inflation_margin(*problem.scene, spacing.value, translation_extent);
      }
      const auto& w = space.copy().weights();
      l = displacement_per_distance(*problem.scene, w[0], w[1], space.weight());
    }
    return inflation_margin(l, spacing.segment_length(space.extent()));
  });
}

/// What the problem's robots sweep along a motion (local/motion_sweep.hpp),
/// for the per-motion margins of the local planner: the scene's rigid
/// robots, or the hypercube's point robot.
inline MotionSweep problem_motion_sweep(const Problem& problem) {
  if (problem.scene) return MotionSweep::of_scene(*problem.scene);
  if (problem.hypercube) return MotionSweep::of_point(problem.hypercube->dimension);
  throw InputError("problem '" + problem.name + "' has no geometry to inflate");
}

}  // namespace nncd
