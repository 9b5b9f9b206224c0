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
/// RealVectorStateSpace(d) for the hypercube; OMPL's default weights, every
/// translation bounded by the problem's box (Problem::lower, upper).
inline ompl::base::StateSpacePtr make_ompl_problem_space(const Problem& problem) {
  namespace ob = ompl::base;
  ob::StateSpacePtr space = make_ompl_space(parse_space_spec(problem.space()));
  ob::RealVectorBounds bounds(static_cast<unsigned>(problem.lower.size()));
  bounds.low = problem.lower;
  bounds.high = problem.upper;
  const auto bound = [&](const auto& self, ob::StateSpace& s) -> void {
    if (auto* r = dynamic_cast<ob::RealVectorStateSpace*>(&s)) {
      if (r->getDimension() != bounds.low.size())
        throw InputError("problem '" + problem.name + "': its box has " + std::to_string(bounds.low.size()) +
                         " axes, its space " + problem.space() + " a translation of " +
                         std::to_string(r->getDimension()));
      r->setBounds(bounds);
    } else if (auto* c = dynamic_cast<ob::CompoundStateSpace*>(&s)) {
      for (unsigned i = 0; i < c->getSubspaceCount(); ++i) self(self, *c->getSubspace(i));
    }
  };
  bound(bound, *space);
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
