// Uses the installed package: parses a spec, dispatches to the typed space,
// evaluates a distance and the connection radius of Eq. 1 for SE(3). With
// nncd::ompl (NNCD_CONSUMER_OMPL), also solves a small OMPL problem with
// RRTstar on nncd's backend, profiled, and checks a scenario's start state
// with nncd's collision checker installed in OMPL. Exits non-zero unless
// everything is finite and positive (and, with OMPL, solved, counted and the
// start valid).

#include <cmath>
#include <cstdio>
#include <vector>

#include "nncd/space/dispatch.hpp"
#include "nncd/volume/radius.hpp"

#ifdef NNCD_CONSUMER_OMPL
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include "nncd/ompl/collision_checker.hpp"
#include "nncd/ompl/nearest_neighbors.hpp"
#include "nncd/ompl/profile.hpp"
#include "nncd/scenario/scenario.hpp"

// An SE(2) robot in the unit square with a disc in the middle.
bool ompl_ok() {
  namespace ob = ompl::base;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0.0);
  bounds.setHigh(1.0);
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State* s) {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    const double dx = se2->getX() - 0.5, dy = se2->getY() - 0.5;
    return dx * dx + dy * dy > 0.04;
  });
  si->setup();
  ob::ScopedState<ob::SE2StateSpace> start(si), goal(si);
  start->setXY(0.1, 0.5);
  goal->setXY(0.9, 0.5);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(start, goal);
  auto planner = std::make_shared<ompl::geometric::RRTstar>(si);
  planner->setProblemDefinition(pdef);

  nncd::use_nncd_nearest_neighbors(*planner, "kd_tree");           // the one line
  const nncd::OmplProfile p = nncd::profile_solve(*planner, 0.5);  // the one call
  std::printf("nncd_consumer: %s\n", p.to_json().c_str());
  if (!(p.solved && p.profile.count(nncd::Primitive::kCd) > 0 && p.profile.count(nncd::Primitive::kNearest) > 0))
    return false;

  // nncd's collision checker in OMPL, on a scenario's problem: one call.
  const nncd::Problem problem = nncd::make_scenario("random_polygons:polygons=5,robots=1");
  auto psi = std::make_shared<ob::SpaceInformation>(nncd::make_ompl_problem_space(problem));
  const auto checker = nncd::use_nncd_collision_checker(psi, problem);
  psi->setup();
  const auto ppdef = nncd::make_ompl_problem_definition(psi, problem);
  const bool start_valid = psi->isValid(ppdef->getStartState(0));
  std::printf("nncd_consumer: %s start valid %d, %llu FCL check(s)\n", problem.name.c_str(), start_valid,
              static_cast<unsigned long long>(checker->stats().calls));
  return start_valid && checker->stats().calls == 1;
}
#else
bool ompl_ok() { return true; }
#endif

int main() {
  const nncd::SpaceSpec spec = nncd::parse_space_spec("SE3");
  const nncd::ConnectionRadius r = nncd::connection_radius(spec.atoms(), 1000.0, 1.0);

  const double d = nncd::with_space(spec, [](const auto& space) {
    nncd::Rng rng(1);
    std::vector<double> a(space.state_size()), b(space.state_size());
    space.sample(rng, a.data());
    space.sample(rng, b.data());
    return space.distance(a.data(), b.data());
  });

  std::printf("nncd_consumer: SE3 dimension %d, r_n(1000) = %.6g, k_n = %.6g, a distance = %.6g\n", r.dimension, r.r_n,
              nncd::k_n_real(r.dimension, 1000.0), d);
  const bool ok = r.dimension == 6 && std::isfinite(r.r_n) && r.r_n > 0.0 && std::isfinite(d) && d >= 0.0;
  if (!ok) {
    std::fprintf(stderr, "nncd_consumer: FAIL: expected dimension 6 and a finite positive r_n\n");
    return 1;
  }
  if (!ompl_ok()) {
    std::fprintf(stderr,
                 "nncd_consumer: FAIL: OMPL's RRTstar on nncd's backend did not solve, or was not profiled, "
                 "or nncd's checker in OMPL rejected the start\n");
    return 1;
  }
  std::printf("nncd_consumer: OK\n");
  return 0;
}
