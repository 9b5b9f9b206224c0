#include "nncd/collision/hypercube_checker.hpp"

#include <cmath>

#include "nncd/core/error.hpp"

namespace nncd {

HypercubeChecker::HypercubeChecker(const HypercubeWorld& world, const CheckerOptions& options)
    : world_(world), dimension_(world.dimension), lower_(world.lower), upper_(world.upper) {
  if (world.dimension < 1)
    throw InputError("hypercube checker: dimension must be >= 1, got " + std::to_string(world.dimension));
  if (!std::isfinite(world.lower) || !std::isfinite(world.upper) || !(world.lower <= world.upper))
    throw InputError("hypercube checker: obstacle needs finite lower <= upper, got [" + std::to_string(world.lower) +
                     ", " + std::to_string(world.upper) + "]");
  if (!std::isfinite(options.margin) || options.margin < 0.0)
    throw InputError("hypercube checker: margin must be finite and >= 0, got " + std::to_string(options.margin));
  margin_ = options.margin;
  margin2_ = margin_ * margin_;
}

}  // namespace nncd
