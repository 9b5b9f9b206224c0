// The dD hypercube (paper Sec. 4.3, Fig. 2d): a point robot in [0,1]^d and a
// centred axis-aligned cube of measure mu, from the origin to (1,...,1), so
// that the straight line runs through the obstacle's centre.

#include <cmath>
#include <string>

#include "nncd/core/error.hpp"
#include "nncd/core/format.hpp"
#include "nncd/scenario/scenario.hpp"

namespace nncd {

Problem make_hypercube(const HypercubeParams& params) {
  if (params.d < 1 || params.d > HypercubeParams::kMaxDimension)
    throw InputError("hypercube: d=" + std::to_string(params.d) + " is out of range; accepted: 1.." +
                     std::to_string(HypercubeParams::kMaxDimension));
  if (!(params.mu >= 0.0 && params.mu < 1.0))
    throw InputError("hypercube: mu=" + format_number(params.mu) + " is out of range; accepted: [0, 1)");

  HypercubeWorld world;
  world.dimension = params.d;
  if (params.mu > 0.0) {
    const double side = std::pow(params.mu, 1.0 / params.d);
    world.lower = 0.5 - 0.5 * side;
    world.upper = 0.5 + 0.5 * side;
  } else {
    // No obstacle: a zero-measure box (lower == upper) outside [0,1]^d. A
    // degenerate box at the centre would make the exact centre invalid, and
    // bisection on the diagonal checks that very point first.
    world.lower = world.upper = -1.0;
  }

  Problem problem;
  problem.name = "hypercube:d=" + std::to_string(params.d) + ",mu=" + format_number(params.mu);
  problem.lower.assign(params.d, 0.0);
  problem.upper.assign(params.d, 1.0);
  problem.start.assign(params.d, 0.0);
  problem.goal.assign(params.d, 1.0);
  problem.hypercube = world;
  return problem;
}

}  // namespace nncd
