#pragma once
// The typed C-space of a Problem, bounded by its box: the space of its spec
// (Problem::space()) dispatched by with_space() in the robots' family
// (RealVector, Power<SE2>, Power<SE3>; OMPL's default weights), robot i's
// translation bounded by Problem::robot_box(i) (the problem's box unless it
// gives each robot its own). It calls the callable once with the typed
// space, so that what runs under it inlines.

#include <stdexcept>
#include <string>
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
    const auto box = [&](int robot) {
      Problem::Box b = problem.robot_box(robot);
      if (b.lower.size() != axes || b.upper.size() != axes)
        throw std::invalid_argument("with_problem_space: the bounds do not match the problem's translations");
      return b;
    };
    if constexpr (std::is_same_v<S, RealVector>) {
      Problem::Box b = box(0);
      space.set_bounds(std::move(b.lower), std::move(b.upper));
      return f(space);
    } else {
      if (!problem.robot_bounds.empty() && problem.robot_bounds.size() != static_cast<std::size_t>(space.copies()))
        throw std::invalid_argument("with_problem_space: " + std::to_string(problem.robot_bounds.size()) +
                                    " robot boxes for " + std::to_string(space.copies()) + " robots");
      std::vector<typename S::Copy> robots;
      for (int i = 0; i < space.copies(); ++i) {
        auto robot = space.copy(i);
        Problem::Box b = box(i);
        robot.template part<0>().set_bounds(std::move(b.lower), std::move(b.upper));
        robots.push_back(std::move(robot));
      }
      return f(S(std::move(robots), space.weight()));
    }
  });
}

}  // namespace nncd
