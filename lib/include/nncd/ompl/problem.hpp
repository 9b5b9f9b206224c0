#pragma once
// A Problem as OMPL sees it: its C-space as OMPL.app builds it and a
// ProblemDefinition with its start and goal (the OMPL side of
// ompl/collision_checker.hpp's validity checker).

#include <memory>
#include <string>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "nncd/core/error.hpp"
#include "nncd/ompl/space.hpp"
#include "nncd/ompl/state_reader.hpp"
#include "nncd/scenario/problem.hpp"
#include "nncd/space/spec.hpp"

namespace nncd {

/// The problem's C-space as OMPL.app builds it: SE3StateSpace / SE2StateSpace
/// for one robot, a CompoundStateSpace of k of them (weight 1 each) for k,
/// RealVectorStateSpace(d) for the hypercube; OMPL's default weights, robot
/// i's translation bounded by Problem::robot_box(i) (the problem's box unless
/// it gives each robot its own), as with_problem_space() bounds nncd's typed
/// space. Set up.
inline ompl::base::StateSpacePtr make_ompl_problem_space(const Problem& problem) {
  namespace ob = ompl::base;
  ob::StateSpacePtr space = make_ompl_space(parse_space_spec(problem.space()));
  // Depth first, the translations come robot by robot.
  int robot = 0;
  const auto bound = [&](const auto& self, ob::StateSpace& s) -> void {
    if (auto* r = dynamic_cast<ob::RealVectorStateSpace*>(&s)) {
      const Problem::Box box = problem.robot_box(robot++);
      if (r->getDimension() != box.lower.size() || box.upper.size() != box.lower.size())
        throw InputError("problem '" + problem.name + "': its box has " + std::to_string(box.lower.size()) +
                         " axes, its space " + problem.space() + " a translation of " +
                         std::to_string(r->getDimension()));
      ob::RealVectorBounds bounds(r->getDimension());
      bounds.low = box.lower;
      bounds.high = box.upper;
      r->setBounds(bounds);
    } else if (auto* c = dynamic_cast<ob::CompoundStateSpace*>(&s)) {
      for (unsigned i = 0; i < c->getSubspaceCount(); ++i) self(self, *c->getSubspace(i));
    }
  };
  bound(bound, *space);
  if (!problem.robot_bounds.empty() && static_cast<std::size_t>(robot) != problem.robot_bounds.size())
    throw InputError("problem '" + problem.name + "': " + std::to_string(problem.robot_bounds.size()) +
                     " robot boxes for a space of " + std::to_string(robot) + " translations");
  space->setup();
  return space;
}

/// A ProblemDefinition on `si` with the problem's start and goal states.
inline ompl::base::ProblemDefinitionPtr make_ompl_problem_definition(const ompl::base::SpaceInformationPtr& si,
                                                                     const Problem& problem) {
  namespace ob = ompl::base;
  const ob::StateSpace& space = *si->getStateSpace();
  detail::check_layout(detail::OmplStateReader(space), space, problem);
  ob::ScopedState<> start(si), goal(si);
  copy_to_ompl(space, problem.start.data(), start.get());
  copy_to_ompl(space, problem.goal.data(), goal.get());
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);
  return pdef;
}

}  // namespace nncd
