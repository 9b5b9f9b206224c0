// nncd's R-NN rule on OMPL's roadmap planners (ompl/radius_connection.hpp):
// every neighbourhood PRMstar and LazyPRMstar ask for while they plan is
// exactly the milestones within Eq. 1's radius at the roadmap's size, found
// by brute force over the roadmap with OMPL's distance and the volume
// module's radius (and in the translations alone where the heuristic
// projects); the atoms carry the OMPL space's bounds; bad requests are
// InputErrors.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/util/RandomNumbers.h>

#include "nncd/core/error.hpp"
#include "nncd/ompl/radius_connection.hpp"
#include "nncd/ompl/space.hpp"
#include "nncd/volume/radius.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

const bool kSeeded = [] {
  ompl::RNG::setSeed(11);
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  return true;
}();

// The planners with their strategy, graph and state map in reach.
struct Prm : og::PRMstar {
  using PRM::connectionStrategy_;
  using PRM::g_;
  using PRM::stateProperty_;
  using PRMstar::PRMstar;
};
struct LazyPrm : og::LazyPRMstar {
  using LazyPRM::connectionStrategy_;
  using LazyPRM::g_;
  using LazyPRM::stateProperty_;
  using LazyPRMstar::LazyPRMstar;
};

// SE(2) with its translation in [0, side]^2 (OMPL's weights: SO(2) 0.5),
// a wall across the middle with a gap, start and goal either side of it.
struct Se2Problem {
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;

  explicit Se2Problem(double side) {
    auto space = std::make_shared<ob::SE2StateSpace>();
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0.0);
    bounds.setHigh(side);
    space->setBounds(bounds);
    si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([side](const ob::State* s) {
      const auto* q = s->as<ob::SE2StateSpace::StateType>();
      return !(q->getX() > 0.45 * side && q->getX() < 0.55 * side && q->getY() < 0.8 * side);
    });
    si->setStateValidityCheckingResolution(0.01);
    si->setup();
    pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<ob::SE2StateSpace> start(si), goal(si);
    start->setXY(0.1 * side, 0.1 * side);
    start->setYaw(0.0);
    goal->setXY(0.9 * side, 0.1 * side);
    goal->setYaw(1.0);
    pdef->setStartAndGoalStates(start, goal);
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    objective->setCostThreshold(ob::Cost(0.0));  // never met: the planner runs its budget
    pdef->setOptimizationObjective(objective);
  }
};

double translation_distance(const ob::State* a, const ob::State* b) {
  const auto* p = a->as<ob::SE2StateSpace::StateType>();
  const auto* q = b->as<ob::SE2StateSpace::StateType>();
  return std::hypot(p->getX() - q->getX(), p->getY() - q->getY());
}

struct Checked {
  std::size_t queries = 0, neighbours = 0;
};

// P plans until its strategy has answered `milestones` queries (OMPL's PRM
// also adds the states of its expansion phase's bounce walks without asking
// the strategy, and enters that phase after a fixed time: a budget in
// milestones would leave a slow run, under ASan on a loaded machine, fewer
// queries); every neighbourhood its strategy returns is compared with the
// brute-force one.
template <class P>
Checked plan_checking_every_neighbourhood(double side, nncd::Connection connection, double eta, std::size_t milestones,
                                          bool expect_projection) {
  Se2Problem problem(side);
  P planner(problem.si);
  planner.setProblemDefinition(problem.pdef);
  nncd::use_radius_connection(planner, connection, eta, milestones);
  const std::vector<nncd::Atom> atoms = *nncd::nncd_atoms_of(*problem.si->getStateSpace());
  const nncd::ConnectionRadius at_max = nncd::connection_radius(atoms, static_cast<double>(milestones), eta);
  const bool projects =
      connection == nncd::Connection::kRadiusHeuristic && at_max.heuristic_applies && at_max.heuristic_r_n > at_max.r_n;
  EXPECT_EQ(projects, expect_projection) << "r_n " << at_max.r_n << ", projected " << at_max.heuristic_r_n;

  auto inner = planner.connectionStrategy_;
  Checked checked;
  std::atomic<std::size_t> answered{0};  // read by PRM's solution thread through the termination condition
  using Vertex = typename P::Vertex;
  planner.setConnectionStrategy([&](const Vertex m) -> const std::vector<Vertex>& {
    const std::vector<Vertex>& got = inner(m);
    const nncd::ConnectionRadius r =
        nncd::connection_radius(atoms, static_cast<double>(std::max<std::size_t>(planner.milestoneCount(), 2)), eta);
    std::vector<Vertex> expected;
    for (const Vertex v : boost::make_iterator_range(boost::vertices(planner.g_))) {
      if (v == m) continue;
      const ob::State* a = planner.stateProperty_[m];
      const ob::State* b = planner.stateProperty_[v];
      // SE(2)'s translation weight is 1: the projection is the plane's distance.
      const bool within =
          projects ? translation_distance(a, b) <= r.heuristic_r_n : problem.si->distance(a, b) <= r.r_n;
      if (within) expected.push_back(v);
    }
    std::vector<Vertex> sorted = got;
    std::sort(sorted.begin(), sorted.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(sorted, expected) << "milestone " << m << " of " << planner.milestoneCount();
    ++checked.queries;
    checked.neighbours += got.size();
    ++answered;
    return got;
  });
  planner.solve(ob::PlannerTerminationCondition([&] { return answered >= milestones; }));
  return checked;
}

TEST(OmplRadiusConnection, PrmStarAsksExactlyTheMilestonesWithinEq1sRadius) {
  const Checked c = plan_checking_every_neighbourhood<Prm>(1.0, nncd::Connection::kRadius, 1.0, 300, false);
  EXPECT_GE(c.queries, 298u);
  EXPECT_GT(c.neighbours, 2 * c.queries);  // real neighbourhoods, not empty ones
}

TEST(OmplRadiusConnection, LazyPrmStarWithEtaTwo) {
  const Checked c = plan_checking_every_neighbourhood<LazyPrm>(1.0, nncd::Connection::kRadius, 2.0, 300, false);
  EXPECT_GE(c.queries, 298u);
  EXPECT_GT(c.neighbours, 2 * c.queries);
}

// A floor 100 units across: r_n exceeds SO(2)'s weighted extent (pi / 2)
// and the plane's radius is the larger, so Sec. 5.3's heuristic projects.
TEST(OmplRadiusConnection, TheHeuristicProjectsOntoTheTranslations) {
  const Checked c = plan_checking_every_neighbourhood<Prm>(100.0, nncd::Connection::kRadiusHeuristic, 1.0, 300, true);
  EXPECT_GE(c.queries, 298u);
  EXPECT_GT(c.neighbours, 2 * c.queries);
}

// Where it does not apply (a unit floor: r_n stays below pi / 2) the
// heuristic is plain R-NN.
TEST(OmplRadiusConnection, WithoutSaturationTheHeuristicIsPlainRnn) {
  const Checked c =
      plan_checking_every_neighbourhood<LazyPrm>(1.0, nncd::Connection::kRadiusHeuristic, 1.0, 300, false);
  EXPECT_GE(c.queries, 298u);
}

TEST(OmplRadiusConnection, AtomsCarryTheOmplSpacesBounds) {
  Se2Problem problem(7.5);
  const std::vector<nncd::Atom> atoms = *nncd::nncd_atoms_of(*problem.si->getStateSpace());
  ASSERT_EQ(atoms.size(), 2u);
  EXPECT_EQ(atoms[0].lower, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(atoms[0].upper, (std::vector<double>{7.5, 7.5}));
  EXPECT_DOUBLE_EQ(atoms[0].measure(), 7.5 * 7.5);
  EXPECT_DOUBLE_EQ(atoms[1].weight, 0.5);
}

TEST(OmplRadiusConnection, BadRequestsAreInputErrors) {
  Se2Problem problem(1.0);
  og::PRMstar planner(problem.si);
  const auto message = [&](nncd::Connection c, double eta) -> std::string {
    try {
      nncd::use_radius_connection(planner, c, eta, 100);
    } catch (const nncd::InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(nncd::Connection::kKNearest, 1.0).find("K-NN is OMPL's own strategy"), std::string::npos);
  EXPECT_NE(message(nncd::Connection::kRadius, 0.0).find("eta must be positive"), std::string::npos);
  // Dubins derives from SE2 but is not its metric: no nncd equivalent.
  auto dubins = std::make_shared<ob::DubinsStateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0.0);
  bounds.setHigh(1.0);
  dubins->setBounds(bounds);
  og::PRMstar other(std::make_shared<ob::SpaceInformation>(dubins));
  try {
    nncd::use_radius_connection(other, nncd::Connection::kRadius);
    ADD_FAILURE() << "no InputError for a Dubins space";
  } catch (const nncd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has no nncd equivalent"), std::string::npos) << e.what();
  }
}

}  // namespace
