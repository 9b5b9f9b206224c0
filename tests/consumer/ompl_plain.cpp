// A standard OMPL program, built the way OMPL's documentation builds one
// (find_package(ompl), OMPL_INCLUDE_DIRS, OMPL_LIBRARIES), that adds nncd's
// NN adapter to OMPL's RRTstar. Checks the adapter against OMPL's own linear
// structure on the same states (0 mismatches in nearest, k-NN and R-NN),
// then plans with it. Exits non-zero on any mismatch or no solution.

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cstdio>
#include <vector>

#include "nncd/ompl/nearest_neighbors.hpp"

namespace ob = ompl::base;

int main() {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(7);
  auto space = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds bounds(3);
  bounds.setLow(-1.0);
  bounds.setHigh(1.0);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State* s) {
    const auto* se3 = s->as<ob::SE3StateSpace::StateType>();
    return se3->getX() * se3->getX() + se3->getY() * se3->getY() > 0.09;  // a pillar of radius 0.3
  });
  si->setup();

  // The adapter against OMPL's linear scan, elements as State pointers.
  std::vector<ob::State*> states;
  auto sampler = si->allocStateSampler();
  for (int i = 0; i < 500; ++i) {
    states.push_back(si->allocState());
    sampler->sampleUniform(states.back());
  }
  const auto distance = [&](const ob::State* a, const ob::State* b) { return si->distance(a, b); };
  ompl::NearestNeighborsLinear<ob::State*> linear;
  linear.setDistanceFunction(distance);
  std::unique_ptr<nncd::OmplNearestNeighbors<ob::State*>> adapter;
  {
    const nncd::OmplNnScope scope(nncd::OmplNnContext{si, "kd_tree", {}});
    adapter = std::make_unique<nncd::OmplNearestNeighbors<ob::State*>>();
  }
  adapter->setDistanceFunction(distance);
  for (ob::State* s : states) {
    linear.add(s);
    adapter->add(s);
  }
  int mismatches = 0;
  std::vector<ob::State*> want, got;
  for (int i = 0; i < 100; ++i) {
    ob::State* q = si->allocState();
    sampler->sampleUniform(q);
    mismatches += linear.nearest(q) != adapter->nearest(q);
    linear.nearestK(q, 10, want);
    adapter->nearestK(q, 10, got);
    mismatches += want != got;
    linear.nearestR(q, 0.8, want);
    adapter->nearestR(q, 0.8, got);
    mismatches += want != got;
    si->freeState(q);
  }
  std::printf("ompl_plain_consumer: %d mismatches against OMPL's NearestNeighborsLinear (%s mode)\n", mismatches,
              adapter->uses_nncd() ? "nncd" : "fallback");

  ob::ScopedState<ob::SE3StateSpace> start(si), goal(si);
  start->setXYZ(-0.8, 0.0, 0.0);
  start->rotation().setIdentity();
  goal->setXYZ(0.8, 0.0, 0.0);
  goal->rotation().setIdentity();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);
  auto planner = std::make_shared<ompl::geometric::RRTstar>(si);
  planner->setProblemDefinition(pdef);
  nncd::use_nncd_nearest_neighbors(*planner, "kd_tree");
  const bool solved = planner->solve(ob::timedPlannerTerminationCondition(0.5)) == ob::PlannerStatus::EXACT_SOLUTION;
  std::printf("ompl_plain_consumer: RRTstar with nncd's kd_tree %s\n", solved ? "solved" : "did not solve");
  for (ob::State* s : states) si->freeState(s);
  return mismatches == 0 && solved && adapter->uses_nncd() ? 0 : 1;
}
