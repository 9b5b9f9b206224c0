#pragma once
// The typed C-space of a Problem, bounded by its box: SE(2) / SE(3) for one
// robot, their Powers for several (OMPL's default weights, as the problem's
// space spec says), R^d for the hypercube. Like with_space(), it calls the
// callable once with the typed space, so that what runs under it inlines.

#include <stdexcept>
#include <utility>
#include <vector>

#include "nncd/scenario/problem.hpp"
#include "nncd/space/euclidean.hpp"
#include "nncd/space/power.hpp"
#include "nncd/space/se2.hpp"
#include "nncd/space/se3.hpp"

namespace nncd {

template <class F>
decltype(auto) with_problem_space(const Problem& problem, F&& f) {
  if (problem.hypercube) {
    RealVector box(problem.hypercube->dimension);
    box.set_bounds(problem.lower, problem.upper);
    return f(box);
  }
  if (!problem.scene) throw std::invalid_argument("with_problem_space: the problem has no geometry");
  const Scene& scene = *problem.scene;
  const auto axes = [&](int n) {
    if (static_cast<int>(problem.lower.size()) != n || static_cast<int>(problem.upper.size()) != n)
      throw std::invalid_argument("with_problem_space: the bounds do not match the robots' translations");
    return std::pair{problem.lower, problem.upper};
  };
  // The Power branch is the one return type for both robot counts: a Power
  // of one copy is the same space as the copy.
  if (scene.pose == PoseKind::kPlanar) {
    SE2 robot = make_se2();
    auto [lo, hi] = axes(2);
    robot.template part<0>().set_bounds(lo, hi);
    return f(Power<SE2>(robot, scene.robot_count()));
  }
  SE3 robot = make_se3();
  auto [lo, hi] = axes(3);
  robot.template part<0>().set_bounds(lo, hi);
  return f(Power<SE3>(robot, scene.robot_count()));
}

}  // namespace nncd
