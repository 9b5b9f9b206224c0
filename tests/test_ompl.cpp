// nncd inside OMPL (nncd/ompl/): the space mapping against OMPL's distance,
// the adapter against ompl::NearestNeighborsLinear on every supported space
// and backend (the way OMPL tests its own structures), its fallbacks, OMPL's
// PRMstar and RRTstar solving with it, and profile_solve's accounting.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/RandomNumbers.h>

#include "nncd/ompl/nearest_neighbors.hpp"
#include "nncd/ompl/profile.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// OMPL's samplers draw from one process-wide RNG: seed it before one exists.
const bool kSeeded = [] {
  ompl::RNG::setSeed(7);
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  return true;
}();

// Every supported shape: plain atoms, the rigid bodies with their weights,
// weighted and repeated compounds (translations bounded in [-2, 3]).
const std::vector<std::string> kSpecs = {
    "R3", "SO2", "SO3", "SE2", "SE3:1,0.5", "SE3^2", "SE2^3", "R2:1xSO2:0.5xR3", "R2:2xSO3:0.7", "T2"};

void widen_bounds(ob::StateSpace& space) {
  if (auto* r = dynamic_cast<ob::RealVectorStateSpace*>(&space)) {
    ob::RealVectorBounds b(r->getDimension());
    b.setLow(-2.0);
    b.setHigh(3.0);
    r->setBounds(b);
  } else if (auto* c = dynamic_cast<ob::CompoundStateSpace*>(&space)) {
    for (unsigned i = 0; i < c->getSubspaceCount(); ++i) widen_bounds(*c->getSubspace(i));
  }
}

ob::SpaceInformationPtr make_si(const std::string& spec) {
  ob::StateSpacePtr space = nncd::make_ompl_space(nncd::parse_space_spec(spec));
  widen_bounds(*space);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State*) { return true; });
  si->setup();
  return si;
}

// States with the seams in: some SO(2) angles within 1e-3 of +-pi, some
// SO(3) quaternions negated copies of earlier ones (the same rotation), and
// exact duplicates of earlier states.
std::vector<ob::State*> sample_states(const ob::SpaceInformation& si, const nncd::SpaceSpec& spec, int n,
                                      std::mt19937& rng) {
  const ob::StateSpace& space = *si.getStateSpace();
  const std::vector<nncd::Atom> atoms = spec.atoms();
  const int size = nncd::state_size_of(atoms);
  auto sampler = space.allocDefaultStateSampler();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ob::State*> out;
  std::vector<double> x(static_cast<std::size_t>(size));
  for (int i = 0; i < n; ++i) {
    ob::State* s = space.allocState();
    const double kind = u(rng);
    if (kind < 0.1 && !out.empty()) {
      space.copyState(s, out[rng() % out.size()]);  // a duplicate
    } else {
      sampler->sampleUniform(s);
      nncd::copy_from_ompl(space, s, size, x.data());
      for (const nncd::Atom& a : atoms) {
        double* v = x.data() + a.offset;
        if (a.kind == nncd::AtomKind::kSO2 && kind < 0.4)
          *v = (u(rng) < 0.5 ? -1 : 1) * (std::numbers::pi - 1e-3 * u(rng));
        if (a.kind == nncd::AtomKind::kSO3 && kind < 0.4 && !out.empty()) {
          std::vector<double> y(static_cast<std::size_t>(size));
          nncd::copy_from_ompl(space, out.back(), size, y.data());
          for (int k = 0; k < 4; ++k) v[k] = -y[static_cast<std::size_t>(a.offset + k)];
        }
      }
      nncd::copy_to_ompl(space, x.data(), s);
    }
    out.push_back(s);
  }
  return out;
}

void free_states(const ob::SpaceInformation& si, std::vector<ob::State*>& states) {
  for (ob::State* s : states) si.freeState(s);
  states.clear();
}

std::vector<double> distances(const ob::SpaceInformation& si, const ob::State* q, const std::vector<ob::State*>& v) {
  std::vector<double> d;
  for (const ob::State* s : v) d.push_back(si.distance(q, s));
  return d;
}

void expect_same(const std::vector<double>& expected, const std::vector<double>& got, const std::string& what) {
  ASSERT_EQ(expected.size(), got.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(expected[i], got[i], 1e-9) << what << " #" << i;
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end())) << what;
}

using Nn = nncd::OmplNearestNeighbors<ob::State*>;

std::unique_ptr<Nn> make_adapter(const ob::SpaceInformationPtr& si, const std::string& backend) {
  nncd::OmplNnScope scope({si, backend, {}});
  auto nn = std::make_unique<Nn>();
  nn->setDistanceFunction([si](ob::State* a, ob::State* b) { return si->distance(a, b); });
  return nn;
}

TEST(OmplSpace, NncdDistanceIsOmplsOnEverySupportedSpace) {
  std::mt19937 rng(1);
  for (const std::string& text : kSpecs) {
    const auto si = make_si(text);
    const std::optional<nncd::SpaceSpec> spec = nncd::nncd_spec_of(*si->getStateSpace());
    ASSERT_TRUE(spec.has_value()) << text;
    if (text != "T2") {  // OMPL has no torus class: it reads back as SO2^2
      EXPECT_EQ(spec->to_string(), nncd::parse_space_spec(text).to_string()) << text;
    }
    std::vector<ob::State*> states = sample_states(*si, *spec, 200, rng);
    nncd::with_space(*spec, [&](const auto& space) {
      const auto size = static_cast<std::size_t>(space.state_size());
      std::vector<double> a(size), b(size);
      for (std::size_t i = 1; i < states.size(); ++i) {
        nncd::copy_from_ompl(*si->getStateSpace(), states[i - 1], space.state_size(), a.data());
        nncd::copy_from_ompl(*si->getStateSpace(), states[i], space.state_size(), b.data());
        const double ompl = si->distance(states[i - 1], states[i]);
        // OMPL rounds an SO(3) part below ~4.5e-5 to 0 (space.hpp): the
        // negated twins hit that; the rest agrees to rounding.
        double slack = 1e-12 * (1.0 + ompl);
        for (const nncd::Atom& atom : space.atoms()) {
          if (atom.kind != nncd::AtomKind::kSO3) continue;
          double dot = 0.0;
          for (int k = 0; k < 4; ++k)
            dot += a[static_cast<std::size_t>(atom.offset + k)] * b[static_cast<std::size_t>(atom.offset + k)];
          if (std::abs(dot) > 1.0 - 1e-9) slack += atom.weight * 4.5e-5;
        }
        EXPECT_NEAR(space.distance(a.data(), b.data()), ompl, slack) << text << " pair " << i;
      }
    });
    free_states(*si, states);
  }
}

TEST(OmplSpace, NestedCompoundsMultiplyWeightsAndUnknownSpacesHaveNone) {
  auto inner = std::make_shared<ob::CompoundStateSpace>();
  inner->addSubspace(std::make_shared<ob::RealVectorStateSpace>(2), 1.0);
  inner->addSubspace(std::make_shared<ob::SO2StateSpace>(), 0.5);
  auto outer = std::make_shared<ob::CompoundStateSpace>();
  outer->addSubspace(inner, 2.0);
  outer->addSubspace(std::make_shared<ob::SE3StateSpace>(), 3.0);
  const auto spec = nncd::nncd_spec_of(*outer);
  ASSERT_TRUE(spec.has_value());
  EXPECT_EQ(spec->to_string(), nncd::parse_space_spec("R2:2xSO2:1xSE3:3,3").to_string());

  EXPECT_FALSE(nncd::nncd_spec_of(ob::DubinsStateSpace()).has_value());  // derives from SE2, other metric
  auto with_dubins = std::make_shared<ob::CompoundStateSpace>();
  with_dubins->addSubspace(std::make_shared<ob::RealVectorStateSpace>(1), 1.0);
  with_dubins->addSubspace(std::make_shared<ob::DubinsStateSpace>(), 1.0);
  EXPECT_FALSE(nncd::nncd_spec_of(*with_dubins).has_value());
}

// OMPL's own test pattern: every answer against NearestNeighborsLinear,
// through random adds and removals.
TEST(OmplNearestNeighbors, MatchesOmplLinearOnEverySpaceAndBackend) {
  const auto& backends = nncd::ompl_backend_names();
  EXPECT_EQ(backends, (std::vector<std::string>{"linear", "kd_tree", "gnat", "cgal_kd", "auto"}));
  std::mt19937 rng(2);
  for (const std::string& text : kSpecs) {
    const auto si = make_si(text);
    const nncd::SpaceSpec spec = *nncd::nncd_spec_of(*si->getStateSpace());
    std::vector<ob::State*> states = sample_states(*si, spec, 160, rng);
    std::vector<ob::State*> queries = sample_states(*si, spec, 12, rng);
    for (const std::string& backend : backends) {
      const std::string what = text + " / " + backend;
      auto nn = make_adapter(si, backend);
      ASSERT_TRUE(nn->uses_nncd()) << what;
      EXPECT_EQ(nn->backend(), backend);
      ompl::NearestNeighborsLinear<ob::State*> oracle;
      oracle.setDistanceFunction([si](ob::State* a, ob::State* b) { return si->distance(a, b); });
      std::vector<ob::State*> in;
      std::vector<ob::State*> got, want;
      for (std::size_t i = 0; i < states.size(); ++i) {
        nn->add(states[i]);
        oracle.add(states[i]);
        in.push_back(states[i]);
        if (i % 3 == 2) {  // remove one at random, and one never added
          ob::State* gone = in[rng() % in.size()];
          in.erase(std::find(in.begin(), in.end(), gone));
          EXPECT_TRUE(nn->remove(gone)) << what;
          oracle.remove(gone);
          EXPECT_FALSE(nn->remove(queries[0])) << what;
        }
        if (i % 20 != 19) continue;
        ASSERT_EQ(nn->size(), oracle.size()) << what;
        for (ob::State* q : queries) {
          EXPECT_NEAR(si->distance(q, nn->nearest(q)), si->distance(q, oracle.nearest(q)), 1e-9) << what;
          for (std::size_t k : {std::size_t{1}, std::size_t{7}, in.size() + 3}) {
            nn->nearestK(q, k, got);
            oracle.nearestK(q, k, want);
            expect_same(distances(*si, q, want), distances(*si, q, got), what + " k=" + std::to_string(k));
          }
          // A radius in a gap of the distances (no tie at the boundary
          // for rounding to decide differently).
          oracle.nearestK(q, in.size(), want);
          const std::vector<double> d = distances(*si, q, want);
          std::size_t cut = std::min<std::size_t>(9, d.size() - 1);
          while (cut + 1 < d.size() && d[cut + 1] - d[cut] < 1e-9) ++cut;
          const double r = cut + 1 < d.size() ? 0.5 * (d[cut] + d[cut + 1]) : d[cut] + 1.0;
          nn->nearestR(q, r, got);
          oracle.nearestR(q, r, want);
          expect_same(distances(*si, q, want), distances(*si, q, got), what + " radius");
        }
      }
      nn->list(got);
      std::sort(got.begin(), got.end());
      std::sort(in.begin(), in.end());
      EXPECT_EQ(got, in) << what;
      nn->clear();
      EXPECT_EQ(nn->size(), 0u);
    }
    free_states(*si, states);
    free_states(*si, queries);
  }
}

TEST(OmplNearestNeighbors, EmptyAndSmallFollowOmplsContract) {
  const auto si = make_si("SE3");
  auto nn = make_adapter(si, "kd_tree");
  ob::ScopedState<> a(si), b(si);
  a.random();
  b.random();
  EXPECT_TRUE(nn->reportsSortedResults());
  EXPECT_THROW(nn->nearest(a.get()), ompl::Exception);
  std::vector<ob::State*> out{b.get()};
  nn->nearestK(a.get(), 3, out);
  EXPECT_TRUE(out.empty());
  nn->nearestR(a.get(), 10.0, out);
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(nn->remove(a.get()));
  nn->add(std::vector<ob::State*>{a.get(), b.get()});
  EXPECT_EQ(nn->nearest(b.get()), b.get());
  nn->nearestK(a.get(), 0, out);
  EXPECT_TRUE(out.empty());
  nn->nearestR(a.get(), -1.0, out);
  EXPECT_TRUE(out.empty());
  EXPECT_TRUE(nn->remove(b.get()));
  EXPECT_EQ(nn->nearest(b.get()), a.get());
}

// Past 1024 ids with most removed, the store is compacted and the index
// rebuilt on the live states: answers must not change.
TEST(OmplNearestNeighbors, CompactsAfterManyRemovals) {
  const auto si = make_si("R3");
  const nncd::SpaceSpec spec = *nncd::nncd_spec_of(*si->getStateSpace());
  std::mt19937 rng(3);
  std::vector<ob::State*> states = sample_states(*si, spec, 1200, rng);
  auto nn = make_adapter(si, "kd_tree");
  ompl::NearestNeighborsLinear<ob::State*> oracle;
  oracle.setDistanceFunction([si](ob::State* a, ob::State* b) { return si->distance(a, b); });
  nn->add(states);
  oracle.add(states);
  for (std::size_t i = 0; i < 900; ++i) {
    EXPECT_TRUE(nn->remove(states[i]));
    oracle.remove(states[i]);
  }
  nn->add(states[0]);  // re-added after its removal
  oracle.add(states[0]);
  ASSERT_EQ(nn->size(), 301u);
  std::vector<ob::State*> got, want;
  for (std::size_t i = 0; i < 20; ++i) {
    nn->nearestK(states[i * 50], 5, got);
    oracle.nearestK(states[i * 50], 5, want);
    expect_same(distances(*si, states[i * 50], want), distances(*si, states[i * 50], got), "after compaction");
  }
  free_states(*si, states);
}

TEST(OmplNearestNeighbors, FallsBackToGnatWhenItCannotUseNncd) {
  const auto si = make_si("R2");
  const auto distance = [si](ob::State* a, ob::State* b) { return si->distance(a, b); };
  ob::ScopedState<> a(si), b(si), q(si);
  a = std::vector<double>{0.0, 0.0};
  b = std::vector<double>{1.0, 1.0};
  q = std::vector<double>{0.9, 0.8};

  Nn outside;  // no scope: the literal setNearestNeighbors<>() line
  EXPECT_FALSE(outside.uses_nncd());
  EXPECT_EQ(outside.backend(), "ompl_gnat");
  outside.setDistanceFunction(distance);
  outside.add(a.get());
  outside.add(b.get());
  EXPECT_EQ(outside.nearest(q.get()), b.get());
  EXPECT_GT(outside.distance_evaluations(), 0u);

  // A space nncd does not know.
  auto dubins = std::make_shared<ob::SpaceInformation>(std::make_shared<ob::DubinsStateSpace>());
  EXPECT_FALSE(make_adapter(dubins, "kd_tree")->uses_nncd());

  // A planner distance that is not the space's: found at the first adds.
  auto nn = make_adapter(si, "kd_tree");
  nn->setDistanceFunction([si](ob::State* x, ob::State* y) { return 2.0 * si->distance(x, y); });
  nn->add(a.get());
  EXPECT_TRUE(nn->uses_nncd());
  nn->add(b.get());
  EXPECT_FALSE(nn->uses_nncd());
  EXPECT_EQ(nn->size(), 2u);
  EXPECT_EQ(nn->nearest(q.get()), b.get());
}

TEST(OmplNearestNeighbors, BackendComesFromTheSetterThenNncdBackendThenTheDefault) {
  const auto si = make_si("R2");
  EXPECT_EQ(make_adapter(si, "")->backend(), nncd::default_nn_backend());
  ::setenv("NNCD_BACKEND", "gnat", 1);
  EXPECT_EQ(make_adapter(si, "")->backend(), "gnat");
  EXPECT_EQ(make_adapter(si, "linear")->backend(), "linear");
  ::setenv("NNCD_BACKEND", "kdtree", 1);
  try {
    make_adapter(si, "");
    ADD_FAILURE() << "an unknown NNCD_BACKEND must throw";
  } catch (const nncd::InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("NNCD_BACKEND"), std::string::npos) << message;
    EXPECT_NE(message.find("'kdtree'"), std::string::npos) << message;
    EXPECT_NE(message.find("kd_tree, gnat, cgal_kd"), std::string::npos) << message;
  }
  ::unsetenv("NNCD_BACKEND");
  EXPECT_THROW(make_adapter(si, "random_grid"), nncd::InputError);
}

// A wall across the unit square with a gap at the top.
struct WallProblem {
  ob::SpaceInformationPtr si = make_si("R2");
  ob::ProblemDefinitionPtr pdef;
  std::shared_ptr<std::uint64_t> checks = std::make_shared<std::uint64_t>(0);

  WallProblem() {
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0.0);
    bounds.setHigh(1.0);
    si->getStateSpace()->as<ob::RealVectorStateSpace>()->setBounds(bounds);
    si->setStateValidityChecker([checks = checks](const ob::State* s) {
      ++*checks;
      const auto* x = s->as<ob::RealVectorStateSpace::StateType>()->values;
      return !(x[0] > 0.45 && x[0] < 0.55 && x[1] < 0.8);
    });
    si->setStateValidityCheckingResolution(0.01);
    si->setup();
    pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(si), goal(si);
    start = std::vector<double>{0.1, 0.1};
    goal = std::vector<double>{0.9, 0.1};
    pdef->setStartAndGoalStates(start, goal);
  }

  // The path, re-checked state by state and motion by motion.
  void expect_valid_solution() const {
    ASSERT_TRUE(pdef->hasExactSolution() || pdef->hasSolution());
    const auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
    ASSERT_GE(path.getStateCount(), 2u);
    EXPECT_TRUE(pdef->getGoal()->isSatisfied(path.getState(path.getStateCount() - 1)));
    for (std::size_t i = 0; i < path.getStateCount(); ++i) EXPECT_TRUE(si->isValid(path.getState(i)));
    for (std::size_t i = 1; i < path.getStateCount(); ++i)
      EXPECT_TRUE(si->checkMotion(path.getState(i - 1), path.getState(i)));
    EXPECT_GT(path.length(), 0.8);  // around the wall, not through it
  }
};

// Unwraps TimedOmplNn; true when the structure answering is nncd's.
template <class T>
bool answers_with_nncd(const std::shared_ptr<ompl::NearestNeighbors<T>>& nn) {
  if (auto* timed = dynamic_cast<const nncd::TimedOmplNn<T>*>(nn.get())) return answers_with_nncd(timed->inner());
  auto* adapter = dynamic_cast<const nncd::OmplNearestNeighbors<T>*>(nn.get());
  return adapter != nullptr && adapter->uses_nncd();
}

template <class P>
bool planner_uses_nncd(P& planner) {
  return answers_with_nncd(planner.*nncd::detail::PlannerAccess<P>::nn());
}

// P on nncd's `backend` solves the wall problem, stopped by until(planner).
template <class P, class Until>
void expect_solves_on_nncd(const std::string& backend, Until until) {
  WallProblem problem;
  P planner(problem.si);
  planner.setProblemDefinition(problem.pdef);
  nncd::use_nncd_nearest_neighbors(planner, backend);
  EXPECT_TRUE(planner_uses_nncd(planner));
  planner.solve(until(planner));
  problem.expect_valid_solution();
}

TEST(OmplPlanners, RrtStarSolvesWithNncdsBackend) {
  expect_solves_on_nncd<og::RRTstar>("kd_tree", [](const og::RRTstar& p) {
    return ob::PlannerTerminationCondition([&p] { return p.numIterations() >= 1500; });
  });
}

TEST(OmplPlanners, PrmStarSolvesWithNncdsBackend) {
  expect_solves_on_nncd<og::PRMstar>("gnat",
                                     [](const og::PRMstar&) { return ob::timedPlannerTerminationCondition(0.5); });
}

TEST(OmplProfile, CountsAgreeWithTheProblemsOwnAndTheProblemIsRestored) {
  WallProblem problem;
  auto planner = std::make_shared<og::RRTstar>(problem.si);
  planner->setProblemDefinition(problem.pdef);
  nncd::use_nncd_nearest_neighbors(*planner);
  const ob::StateValidityCheckerPtr checker = problem.si->getStateValidityChecker();
  const ob::MotionValidatorPtr motion = problem.si->getMotionValidator();
  const std::uint64_t checks0 = *problem.checks;
  const unsigned motions0 = motion->getValidMotionCount() + motion->getInvalidMotionCount();

  // Through the base type, as a SimpleSetup user holds it.
  ob::Planner& base = *planner;
  const nncd::OmplProfile p =
      nncd::profile_solve(base, ob::PlannerTerminationCondition([&] { return planner->numIterations() >= 800; }));
  EXPECT_TRUE(p.solved);
  EXPECT_GT(p.cost, 0.8);
  const nncd::Profile& prof = p.profile;
  EXPECT_EQ(prof.count(nncd::Primitive::kCd), *problem.checks - checks0);
  EXPECT_EQ(prof.count(nncd::Primitive::kLp),
            motion->getValidMotionCount() + motion->getInvalidMotionCount() - motions0);
  EXPECT_GT(prof.count(nncd::Primitive::kCdInLp), 0u);
  EXPECT_LE(prof.count(nncd::Primitive::kCdInLp), prof.count(nncd::Primitive::kCd));
  EXPECT_EQ(prof.count(nncd::Primitive::kNearest), planner->numIterations());  // one per iteration
  EXPECT_GT(prof.count(nncd::Primitive::kRNearest) + prof.count(nncd::Primitive::kKNearest), 0u);
  EXPECT_GT(prof.dist_evals, 0u);
  EXPECT_GE(prof.nn_upkeep, p.vertices);
  EXPECT_GT(prof.nn_seconds(), 0.0);
  EXPECT_GT(prof.cd_seconds(), 0.0);
  EXPECT_GE(prof.time(nncd::Primitive::kLp), prof.time(nncd::Primitive::kCdInLp));
  EXPECT_LE(prof.nn_seconds() + prof.cd_seconds(), prof.total_seconds + 1e-3);
  EXPECT_DOUBLE_EQ(p.chi(), prof.nn_seconds() / prof.cd_seconds());
  EXPECT_TRUE(planner_uses_nncd(*planner));  // the profiler kept the planner's structure
  const std::string json = p.to_json();
  EXPECT_NE(json.find("\"chi\":"), std::string::npos) << json;
  EXPECT_NE(json.find("\"counts\":{\"nn\":" + std::to_string(planner->numIterations()) + ","), std::string::npos)
      << json;
  // The record names the components: nncd's default backend, and the
  // problem's own checker by its class.
  EXPECT_EQ(p.nn_backend, nncd::default_nn_backend());
  EXPECT_NE(json.find("\"nn_backend\":\"" + nncd::default_nn_backend() + "\""), std::string::npos) << json;
  EXPECT_EQ(p.checker, nncd::class_name(typeid(*checker)));
  EXPECT_EQ(p.checker.find('<'), std::string::npos) << p.checker;

  EXPECT_EQ(problem.si->getStateValidityChecker(), checker);
  EXPECT_EQ(problem.si->getMotionValidator(), motion);
  problem.expect_valid_solution();
  // The decorator left behind times nothing (its profiler is gone) and still answers.
  planner->clear();
  planner->solve(ob::PlannerTerminationCondition([&] { return planner->numIterations() >= 800; }));
  problem.expect_valid_solution();
}

TEST(OmplProfile, PrmStarOnOmplsOwnGnat) {
  WallProblem problem;
  og::PRMstar planner(problem.si);
  planner.setProblemDefinition(problem.pdef);
  const nncd::OmplProfile p = nncd::profile_solve(planner, 0.5);
  EXPECT_TRUE(p.solved);
  EXPECT_FALSE(planner_uses_nncd(planner));
  EXPECT_EQ(p.nn_backend, "ompl::NearestNeighborsGNATNoThreadSafety");
  EXPECT_GT(p.profile.count(nncd::Primitive::kKNearest), 0u);
  EXPECT_GT(p.profile.dist_evals, 0u);  // GNAT's distance function, counted
  EXPECT_EQ(p.vertices, planner.milestoneCount());
}

// LazyPRM's vertices are pointers (listS), its states in the roadmap's
// map: the adapter still gets them. Not solved here: OMPL 1.5.2's
// LazyPRMstar leaks states in solve() (reproduced without nncd), which
// LeakSanitizer would report in the ASan run.
TEST(OmplNearestNeighbors, LazyPrmStarGetsNncdThroughItsRoadmapMap) {
  WallProblem problem;
  og::LazyPRMstar planner(problem.si);
  planner.setProblemDefinition(problem.pdef);
  nncd::use_nncd_nearest_neighbors(planner, "cgal_kd");
  EXPECT_TRUE(planner_uses_nncd(planner));
}

}  // namespace
