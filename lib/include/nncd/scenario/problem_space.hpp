#pragma once
// The typed C-space of a Problem, bounded by its box: the space of its spec
// (Problem::space()) dispatched by with_space() in the robots' family
// (RealVector, Power<SE2>, Power<SE3>; OMPL's default weights), every
// translation bounded by the problem's box. It calls the callable once with
// the typed space, so that what runs under it inlines.

#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "nncd/scenario/problem.hpp"
#include "nncd/space/dispatch.hpp"
#include "nncd/space/euclidean.hpp"
#include "nncd/space/power.hpp"
#include "nncd/space/se2.hpp"
#include "nncd/space/se3.hpp"

namespace nncd {

template <class F>
decltype(auto) with_problem_space(const Problem& problem, F&& f) {
  return with_space<SpaceFamily::kRobots>(parse_space_spec(problem.space()), [&](auto space) -> decltype(auto) {
    using S = decltype(space);
    const std::size_t axes = std::is_same_v<S, RealVector>   ? static_cast<std::size_t>(space.dimension())
                             : std::is_same_v<S, Power<SE2>> ? 2u
                                                             : 3u;
    if (problem.lower.size() != axes || problem.upper.size() != axes)
      throw std::invalid_argument("with_problem_space: the bounds do not match the problem's translations");
    if constexpr (std::is_same_v<S, RealVector>) {
      space.set_bounds(problem.lower, problem.upper);
      return f(space);
    } else {
      auto robot = space.copy();
      robot.template part<0>().set_bounds(problem.lower, problem.upper);
      return f(S(robot, space.copies()));
    }
  });
}

}  // namespace nncd
