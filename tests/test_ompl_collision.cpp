// nncd's collision checker inside OMPL (nncd/ompl/collision_checker.hpp):
// pose by pose against FCL called as OMPL.app calls it (behind OMPL.app's
// bounds test) on every data/problems/*.cfg and two scenarios; the motion
// validator against OMPL's DiscreteMotionValidator (the same states, in the
// same order, the same lastValid); OMPL's RRTstar solving with it, the path
// re-checked by the peer; the state layouts it accepts and the errors for
// those it does not.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DiscreteStateSpace.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/RandomNumbers.h>

#include "alloc_counter.hpp"
#include "nncd/core/error.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/ompl/collision_checker.hpp"
#include "nncd/ompl/profile.hpp"
#include "nncd/scenario/omplapp_problem.hpp"
#include "nncd/scenario/problem_space.hpp"
#include "nncd/scenario/scenario.hpp"
#include "peers/omplapp_fcl.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace fs = std::filesystem;

namespace {

// OMPL's samplers draw from one process-wide RNG: seed it before one exists.
const bool kSeeded = [] {
  ompl::RNG::setSeed(11);
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  return true;
}();

const std::string kProblems = std::string(NNCD_DATA_DIR) + "/problems/";
const std::vector<std::string> kScenarios = {"cubicles:robots=2", "random_polygons:polygons=10,robots=2"};

std::vector<std::string> cfg_files() {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(kProblems))
    if (entry.path().extension() == ".cfg") out.push_back(entry.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Every .cfg of data/problems/, then the scenarios.
std::vector<std::string> all_problems() {
  std::vector<std::string> out = cfg_files();
  out.insert(out.end(), kScenarios.begin(), kScenarios.end());
  return out;
}

// Loaded once per name.
const nncd::Problem& problem(const std::string& name) {
  static std::map<std::string, nncd::Problem> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache.emplace(name, name.ends_with(".cfg") ? nncd::load_omplapp_problem(name) : nncd::make_scenario(name))
             .first;
  return it->second;
}

ob::SpaceInformationPtr make_si(const nncd::Problem& p) {
  return std::make_shared<ob::SpaceInformation>(nncd::make_ompl_problem_space(p));
}

// Every translation bound of `space` moved: low -> low + a * size, high -> high + b * size.
void move_bounds(ob::StateSpace& space, double a, double b) {
  if (auto* r = dynamic_cast<ob::RealVectorStateSpace*>(&space)) {
    ob::RealVectorBounds bounds = r->getBounds();
    for (std::size_t i = 0; i < bounds.low.size(); ++i) {
      const double size = bounds.high[i] - bounds.low[i];
      bounds.low[i] += a * size;
      bounds.high[i] += b * size;
    }
    r->setBounds(bounds);
  } else if (auto* c = dynamic_cast<ob::CompoundStateSpace*>(&space)) {
    for (unsigned i = 0; i < c->getSubspaceCount(); ++i) move_bounds(*c->getSubspace(i), a, b);
  }
}

// The reference: FCL as OMPL.app calls it, behind OMPL.app's bounds test
// (FCLStateValidityChecker: si->satisfiesBounds(state) && the FCL wrapper),
// the state read by OMPL's own value addresses.
class Reference {
 public:
  // The space, not the SpaceInformation: a checker inside it holding it would be a cycle.
  Reference(const ob::SpaceInformationPtr& si, const nncd::Problem& p)
      : space_(si->getStateSpace()), peer_(*p.scene), x_(static_cast<std::size_t>(p.state_size())) {}

  bool valid(const ob::State* s) {
    if (!space_->satisfiesBounds(s)) return false;  // what si->satisfiesBounds() asks
    nncd::copy_from_ompl(*space_, s, static_cast<int>(x_.size()), x_.data());
    return peer_.valid(x_.data());
  }

 private:
  ob::StateSpacePtr space_;
  nncd::peers::OmplAppFclChecker peer_;
  std::vector<double> x_;
};

// Every RealVector part of `space` bounded by the problem's box.
void set_translation_bounds(ob::StateSpace& space, const nncd::Problem& p) {
  if (auto* r = dynamic_cast<ob::RealVectorStateSpace*>(&space)) {
    ob::RealVectorBounds bounds(r->getDimension());
    bounds.low = p.lower;
    bounds.high = p.upper;
    r->setBounds(bounds);
  } else if (auto* c = dynamic_cast<ob::CompoundStateSpace*>(&space)) {
    for (unsigned i = 0; i < c->getSubspaceCount(); ++i) set_translation_bounds(*c->getSubspace(i), p);
  }
}

std::vector<double> values_of(const ob::StateSpace& space, const ob::State* s) {
  std::vector<double> out;
  for (unsigned i = 0;; ++i) {
    const double* v = space.getValueAddressAtIndex(const_cast<ob::State*>(s), i);
    if (v == nullptr) break;
    out.push_back(*v);
  }
  return out;
}

std::string show(const std::vector<double>& x) {
  std::string out;
  for (double v : x) {
    if (!out.empty()) out += ',';
    out += std::to_string(v);
  }
  return out;
}

std::vector<ob::State*> sample(const ob::SpaceInformation& si, const ob::StateSpace& from, int n) {
  auto sampler = from.allocDefaultStateSampler();
  std::vector<ob::State*> out(static_cast<std::size_t>(n));
  for (ob::State*& s : out) {
    s = si.allocState();
    sampler->sampleUniform(s);
  }
  return out;
}

void free_states(const ob::SpaceInformation& si, std::vector<ob::State*>& states) {
  for (ob::State* s : states) si.freeState(s);
  states.clear();
}

// ---------------------------------------------------------------------------
// Pose by pose

TEST(OmplSceneValidityChecker, AgreesWithFclAsOmplAppCallsItOnEveryProblem) {
  constexpr int kInBounds = 2000, kAround = 400;
  ASSERT_GE(cfg_files().size(), 3u) << "data/problems/*.cfg not found in " << kProblems;
  int total = 0, total_valid = 0, total_collision = 0;
  for (const std::string& name : all_problems()) {
    SCOPED_TRACE(name);
    const nncd::Problem& p = problem(name);
    const ob::SpaceInformationPtr si = make_si(p);
    const auto checker = nncd::use_nncd_collision_checker(si, p);
    si->setup();
    ASSERT_EQ(si->getStateValidityChecker(), checker);
    Reference reference(si, p);

    // Uniform in the space's bounds, and uniform in the box grown by 2% of
    // its size on every side (out of bounds on some axis for a good part).
    std::vector<ob::State*> states = sample(*si, *si->getStateSpace(), kInBounds);
    const ob::StateSpacePtr around = nncd::make_ompl_problem_space(p);
    move_bounds(*around, -0.02, 0.02);
    for (ob::State* s : sample(*si, *around, kAround)) states.push_back(s);

    int mismatches = 0, valid = 0, out = 0;
    for (const ob::State* s : states) {
      const bool want = reference.valid(s);
      const bool got = si->isValid(s);
      if (got != want && ++mismatches <= 5)
        ADD_FAILURE() << "nncd says " << got << ", FCL as OMPL.app calls it " << want << " at "
                      << show(values_of(*si->getStateSpace(), s));
      valid += got;
      out += !si->satisfiesBounds(s);
    }
    const int n = static_cast<int>(states.size());
    EXPECT_EQ(mismatches, 0);
    // Both answers present on every problem (common over all of them,
    // below), and the bounds test exercised.
    EXPECT_GE(valid, 10) << "valid";
    EXPECT_GE(n - valid - out, 10) << "in collision";
    EXPECT_GE(out, kAround / 20);
    total += n;
    total_valid += valid;
    total_collision += n - valid - out;
    EXPECT_EQ(checker->calls(), static_cast<std::uint64_t>(n));
    EXPECT_EQ(checker->out_of_space_bounds(), static_cast<std::uint64_t>(out));
    EXPECT_EQ(checker->stats().calls, static_cast<std::uint64_t>(n - out));  // the rest reached FCL
    EXPECT_EQ(checker->stats().invalid, static_cast<std::uint64_t>(n - out - valid));

    // No allocation per call (the checker warmed up above).
    const std::uint64_t before = nncd::test::allocation_count();
    int again = 0;
    for (const ob::State* s : states) again += checker->isValid(s);
    EXPECT_EQ(nncd::test::allocation_count(), before);
    EXPECT_EQ(again, valid);
    free_states(*si, states);
  }
  EXPECT_GE(total_valid, total / 20);
  EXPECT_GE(total_collision, total / 20);
}

// The OMPL space's bounds and the problem's box both apply: bounds moved by
// 30% along every axis, states sampled over both boxes.
TEST(OmplSceneValidityChecker, BothTheSpaceBoundsAndTheProblemsBoxApply) {
  for (const std::string& name : {kProblems + "wall_hole.cfg", kScenarios[1]}) {
    SCOPED_TRACE(name);
    const nncd::Problem& p = problem(name);
    const ob::SpaceInformationPtr si = make_si(p);
    move_bounds(*si->getStateSpace(), 0.3, 0.3);
    const auto checker = nncd::use_nncd_collision_checker(si, p);
    si->setup();
    Reference reference(si, p);
    const ob::StateSpacePtr both = nncd::make_ompl_problem_space(p);
    move_bounds(*both, 0.0, 0.3);
    std::vector<ob::State*> states = sample(*si, *both, 2000);
    int mismatches = 0, valid = 0;
    for (const ob::State* s : states) {
      const bool got = si->isValid(s);
      mismatches += got != reference.valid(s);
      valid += got;
    }
    EXPECT_EQ(mismatches, 0);
    EXPECT_GT(valid, 0);
    EXPECT_GT(checker->out_of_space_bounds(), 100u);  // in the problem's box, out of the space's bounds
    EXPECT_GT(checker->stats().out_of_bounds, 100u);  // in the space's bounds, out of the problem's box
    free_states(*si, states);
  }
}

// Robots in their own sections (Problem::robot_bounds): each SE(3) factor of
// OMPL's space has its robot's box, OMPL's extent and measure are nncd's, and
// OMPL's sampler keeps every robot in its box.
TEST(OmplProblemSpace, EachRobotIsBoundedByItsOwnBoxAsInNncdsSpace) {
  const nncd::Problem p = nncd::make_scenario("cubicles:robots=3,scale=25,sections=1");
  ASSERT_EQ(p.robot_bounds.size(), 3u);
  const ob::StateSpacePtr space = nncd::make_ompl_problem_space(p);
  auto* robots = space->as<ob::CompoundStateSpace>();
  ASSERT_EQ(robots->getSubspaceCount(), 3u);
  for (unsigned i = 0; i < 3; ++i) {
    const ob::RealVectorBounds& b = robots->getSubspace(i)->as<ob::SE3StateSpace>()->getBounds();
    EXPECT_EQ(b.low, p.robot_box(static_cast<int>(i)).lower) << i;
    EXPECT_EQ(b.high, p.robot_box(static_cast<int>(i)).upper) << i;
  }
  nncd::with_problem_space(p, [&](const auto& s) {
    EXPECT_NEAR(space->getMaximumExtent(), s.extent(), 1e-9 * s.extent());
    EXPECT_NEAR(space->getMeasure(), s.measure(), 1e-9 * s.measure());
  });
  const ob::StateSamplerPtr sampler = space->allocDefaultStateSampler();
  ob::State* state = space->allocState();
  for (int n = 0; n < 500; ++n) {
    sampler->sampleUniform(state);
    const std::vector<double> x = values_of(*space, state);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(x[7 * i + k], p.robot_box(i).lower[k]) << i << " " << k;
        ASSERT_LE(x[7 * i + k], p.robot_box(i).upper[k]) << i << " " << k;
      }
  }
  space->freeState(state);
}

// ---------------------------------------------------------------------------
// Motions

// Records the values of every state it is asked, then answers with `inner`.
class Recorder final : public ob::StateValidityChecker {
 public:
  Recorder(const ob::SpaceInformationPtr& si, std::function<bool(const ob::State*)> inner)
      : StateValidityChecker(si), inner_(std::move(inner)) {}
  bool isValid(const ob::State* s) const override {
    seen.push_back(values_of(*si_->getStateSpace(), s));
    return inner_(s);
  }
  mutable std::vector<std::vector<double>> seen;

 private:
  std::function<bool(const ob::State*)> inner_;
};

TEST(OmplSceneMotionValidator, ChecksTheStatesOfOmplsDiscreteMotionValidatorInItsOrder) {
  constexpr int kMotions = 600;
  ompl::RNG rng;
  for (const std::string& name : {kProblems + "wall_hole.cfg", kProblems + "maze_planar.cfg", kScenarios[1]}) {
    SCOPED_TRACE(name);
    const nncd::Problem& p = problem(name);
    // OMPL's: the peer behind OMPL.app's bounds test, OMPL's own validator.
    const ob::SpaceInformationPtr si_ompl = make_si(p);
    auto reference = std::make_shared<Reference>(si_ompl, p);
    auto seen_ompl =
        std::make_shared<Recorder>(si_ompl, [reference](const ob::State* s) { return reference->valid(s); });
    si_ompl->setStateValidityChecker(seen_ompl);
    auto dmv = std::make_shared<ob::DiscreteMotionValidator>(si_ompl);
    si_ompl->setMotionValidator(dmv);
    si_ompl->setup();
    // nncd's, a recorder put between the validator and the checker.
    const ob::SpaceInformationPtr si = make_si(p);
    const auto checker = nncd::use_nncd_collision_checker(si, p);
    const auto mv = std::dynamic_pointer_cast<nncd::OmplSceneMotionValidator>(si->getMotionValidator());
    ASSERT_NE(mv, nullptr);
    auto seen = std::make_shared<Recorder>(si, [checker](const ob::State* s) { return checker->isValid(s); });
    si->setStateValidityChecker(seen);
    si->setup();
    ASSERT_EQ(si->getStateSpace()->getLongestValidSegmentLength(),
              si_ompl->getStateSpace()->getLongestValidSegmentLength());

    // Motions from a valid state: to a uniform state (long, mostly invalid)
    // or a short way towards one (mostly valid).
    auto sampler = si->allocStateSampler();
    ob::State* towards = si->allocState();
    std::vector<std::pair<ob::State*, ob::State*>> motions;
    for (int i = 0; i < kMotions; ++i) {
      ob::State* a = si->allocState();
      ob::State* b = si->allocState();
      for (int tries = 0; tries < 200; ++tries) {
        sampler->sampleUniform(a);
        if (reference->valid(a)) break;
      }
      sampler->sampleUniform(i % 2 == 0 ? b : towards);
      if (i % 2 == 1) si->getStateSpace()->interpolate(a, towards, rng.uniformReal(0.01, 0.25), b);
      motions.emplace_back(a, b);
    }
    seen_ompl->seen.clear();

    ob::State* last_ompl = si->allocState();
    ob::State* last_nncd = si->allocState();
    int valid = 0, interior_last_valid = 0, state_differences = 0;
    for (int i = 0; i < kMotions; ++i) {
      const auto [a, b] = motions[static_cast<std::size_t>(i)];
      seen->seen.clear();
      seen_ompl->seen.clear();
      bool got = false, want = false;
      if (i % 3 == 0) {
        want = dmv->checkMotion(a, b);
        got = si->checkMotion(a, b);
      } else {  // lastValid, with a state (i % 3 == 1) or without
        std::pair<ob::State*, double> lv_ompl{i % 3 == 1 ? last_ompl : nullptr, -1.0};
        std::pair<ob::State*, double> lv_nncd{i % 3 == 1 ? last_nncd : nullptr, -1.0};
        want = dmv->checkMotion(a, b, lv_ompl);
        got = si->getMotionValidator()->checkMotion(a, b, lv_nncd);
        EXPECT_EQ(lv_nncd.second, lv_ompl.second) << "motion " << i;
        if (!want && i % 3 == 1) {
          EXPECT_EQ(values_of(*si->getStateSpace(), last_nncd), values_of(*si->getStateSpace(), last_ompl))
              << "motion " << i;
        }
        interior_last_valid += !want && lv_ompl.second > 0.0;
      }
      ASSERT_EQ(got, want) << "motion " << i;
      state_differences += seen->seen != seen_ompl->seen;
      ASSERT_EQ(seen->seen.size(), seen_ompl->seen.size()) << "motion " << i;
      valid += got;
    }
    EXPECT_EQ(state_differences, 0);
    // nncd's own local planner (its planners' LP) divides every motion into
    // OMPL's validSegmentCount: on SE(2), SE(3) and their powers, the
    // largest count of the components.
    int count_differences = 0, turns_counted = 0;
    nncd::with_problem_space(p, [&](const auto& space) {
      struct Always {
        bool valid(const double*) { return true; }
      } always;
      nncd::DiscreteMotionValidator lp(
          space, always, nncd::MotionSpacing::resolution(si->getStateSpace()->getLongestValidSegmentFraction()));
      for (const auto& [a, b] : motions) {
        const unsigned want = si->getStateSpace()->validSegmentCount(a, b);
        const std::vector<double> va = values_of(*si->getStateSpace(), a), vb = values_of(*si->getStateSpace(), b);
        count_differences += lp.segment_count(va.data(), vb.data()) != static_cast<int>(want);
        turns_counted += want > std::ceil(space.distance(va.data(), vb.data()) / lp.segment_length());
      }
    });
    EXPECT_EQ(count_differences, 0);
    EXPECT_GT(turns_counted, 0);  // motions the weighted sum alone would divide more coarsely
    EXPECT_GE(valid, kMotions / 5);
    EXPECT_GE(kMotions - valid, kMotions / 5);
    EXPECT_GE(interior_last_valid, 10);
    EXPECT_EQ(mv->getValidMotionCount(), dmv->getValidMotionCount());
    EXPECT_EQ(mv->getInvalidMotionCount(), dmv->getInvalidMotionCount());
    EXPECT_EQ(mv->getValidMotionCount(), static_cast<unsigned>(valid));
    EXPECT_EQ(checker->calls(), mv->checks());  // each one through si->isValid to the nncd checker

    // No allocation per motion once the queue has grown (a first pass).
    si->setStateValidityChecker(checker);
    for (const auto& [a, b] : motions) si->checkMotion(a, b);
    const std::uint64_t before = nncd::test::allocation_count();
    int again = 0;
    for (const auto& [a, b] : motions) again += si->checkMotion(a, b);
    EXPECT_EQ(nncd::test::allocation_count(), before);
    EXPECT_GT(again, 0);

    si->freeState(towards);
    si->freeState(last_ompl);
    si->freeState(last_nncd);
    for (auto& [a, b] : motions) {
      si->freeState(a);
      si->freeState(b);
    }
  }
}

// Per-motion margins in nncd's OMPL motion validator: the states of OMPL's
// DiscreteMotionValidator in its order, both checkMotion forms answering as
// nncd's own local planner with the same sweep; no motion passed that a
// check a hundred times finer refuses, where without margins some are; the
// checker's own margin back after each motion.
TEST(OmplSceneMotionValidator, PerMotionMarginsAreSoundAndAnswerAsNncdsLocalPlanner) {
  constexpr double kCoarse = 0.1;
  for (const std::string& name : {kProblems + "wall_hole.cfg", kScenarios[1]}) {
    SCOPED_TRACE(name);
    const nncd::Problem& p = problem(name);
    const ob::SpaceInformationPtr si = make_si(p), fine_si = make_si(p), plain_si = make_si(p);
    std::shared_ptr<nncd::Checker> checker = p.make_checker();
    nncd::use_nncd_collision_checker(si, p, checker, true);
    nncd::use_nncd_collision_checker(fine_si, p);
    nncd::use_nncd_collision_checker(plain_si, p);
    si->setStateValidityCheckingResolution(kCoarse);
    plain_si->setStateValidityCheckingResolution(kCoarse);
    fine_si->setStateValidityCheckingResolution(kCoarse / 100);
    for (const auto& s : {si, fine_si, plain_si}) s->setup();
    const auto mv = std::dynamic_pointer_cast<nncd::OmplSceneMotionValidator>(si->getMotionValidator());
    ASSERT_NE(mv, nullptr);

    const nncd::MotionSweep sweep = nncd::problem_motion_sweep(p);
    nncd::with_problem_space(p, [&](const auto& space) {
      nncd::DiscreteMotionValidator lp(space, *checker, nncd::MotionSpacing::resolution(kCoarse), &sweep);
      auto sampler = si->allocStateSampler();
      ob::State* a = si->allocState();
      ob::State* towards = si->allocState();
      ob::State* b = si->allocState();
      std::pair<ob::State*, double> last{nullptr, 0.0};
      int passed = 0, missed = 0, differences = 0;
      for (int i = 0; i < 1500; ++i) {
        do sampler->sampleUniform(a);
        while (!si->isValid(a));
        sampler->sampleUniform(towards);
        si->getStateSpace()->interpolate(a, towards, 0.2, b);
        const std::vector<double> va = values_of(*si->getStateSpace(), a), vb = values_of(*si->getStateSpace(), b);
        const bool got = i % 2 == 0 ? mv->checkMotion(a, b) : mv->checkMotion(a, b, last);
        differences += got != lp.valid_motion(va.data(), vb.data());
        const bool truth = fine_si->checkMotion(a, b);
        missed += plain_si->checkMotion(a, b) && !truth;
        if (got) {
          ++passed;
          ASSERT_TRUE(truth) << "motion " << i;
        }
        ASSERT_TRUE(si->isValid(a)) << "the checker's own margin is back";
      }
      EXPECT_EQ(differences, 0);
      EXPECT_GT(passed, 100);
      EXPECT_GT(missed, 0);
      EXPECT_GT(mv->largest_margin(), 0.0);
      si->freeState(a);
      si->freeState(towards);
      si->freeState(b);
    });
  }
  // A checker without per-robot margins is refused, naming it.
  const nncd::Problem& cubicles = problem(kScenarios[0]);
  const ob::SpaceInformationPtr si = make_si(cubicles);
  nncd::OmplCollisionOptions box;
  box.kind = "box";
  box.per_motion_margins = true;
  try {
    nncd::use_nncd_collision_checker(si, cubicles, box);
    ADD_FAILURE() << "the box checker took per-motion margins";
  } catch (const nncd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the box checker takes no per-robot margins"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------
// A planner

TEST(OmplSceneValidityChecker, RrtStarSolvesWallHoleAndThePeerAcceptsThePath) {
  constexpr double kBudgetSeconds = 60.0;
  const std::string cfg = kProblems + "wall_hole.cfg";
  const nncd::Problem& p = problem(cfg);
  const ob::SpaceInformationPtr si = make_si(p);
  // From a temporary: the checker keeps what it needs.
  const auto checker = nncd::use_nncd_collision_checker(si, nncd::load_omplapp_problem(cfg));
  si->setup();
  const ob::ProblemDefinitionPtr pdef = nncd::make_ompl_problem_definition(si, p);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));  // the first solution will do
  pdef->setOptimizationObjective(objective);
  const ob::State* start = pdef->getStartState(0);
  const ob::State* goal = pdef->getGoal()->as<ob::GoalState>()->getState();
  ASSERT_TRUE(si->isValid(start));
  ASSERT_TRUE(si->isValid(goal));
  ASSERT_FALSE(si->checkMotion(start, goal));  // through the wall: the planner has work to do

  og::RRTstar planner(si);
  planner.setProblemDefinition(pdef);
  const auto mv = std::dynamic_pointer_cast<nncd::OmplSceneMotionValidator>(si->getMotionValidator());
  ASSERT_NE(mv, nullptr);
  const std::uint64_t calls0 = checker->calls(), checks0 = mv->checks();
  const nncd::OmplProfile run = nncd::profile_solve(planner, kBudgetSeconds);
  ASSERT_TRUE(run.solved) << run.to_json();
  EXPECT_EQ(run.checker, checker->checker().name());  // the nncd checker inside, through the decorator
  // profile_solve saw every check: CD through its decorator, CD in LP through si.
  EXPECT_EQ(run.profile.count(nncd::Primitive::kCd), checker->calls() - calls0);
  EXPECT_EQ(run.profile.count(nncd::Primitive::kCdInLp), mv->checks() - checks0);
  EXPECT_GT(run.profile.count(nncd::Primitive::kCdInLp), 0u);
  EXPECT_EQ(si->getStateValidityChecker(), checker);  // restored
  EXPECT_EQ(si->getMotionValidator(), mv);

  // Every state, and every motion at a tenth of the planner's resolution, by the peer.
  const auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  ASSERT_GE(path.getStateCount(), 3u);
  EXPECT_EQ(si->distance(path.getState(0), start), 0.0);
  EXPECT_TRUE(pdef->getGoal()->isSatisfied(path.getState(path.getStateCount() - 1)));
  Reference reference(si, p);
  ob::State* x = si->allocState();
  int invalid = 0, checked = 0;
  for (std::size_t i = 0; i < path.getStateCount(); ++i) invalid += !reference.valid(path.getState(i));
  for (std::size_t i = 1; i < path.getStateCount(); ++i) {
    const ob::State* a = path.getState(i - 1);
    const ob::State* b = path.getState(i);
    const unsigned n = 10 * std::max(1u, si->getStateSpace()->validSegmentCount(a, b));
    for (unsigned j = 1; j < n; ++j, ++checked) {
      si->getStateSpace()->interpolate(a, b, static_cast<double>(j) / n, x);
      invalid += !reference.valid(x);
    }
  }
  si->freeState(x);
  EXPECT_EQ(invalid, 0);
  EXPECT_GT(checked, 100);
}

// ---------------------------------------------------------------------------
// Layouts

// Reads back what OMPL's value addresses give, on layouts built four ways.
TEST(OmplSceneValidityChecker, ReadsEveryAcceptedLayoutInOmplsValueOrder) {
  struct Case {
    std::string problem;
    ob::StateSpacePtr space;
  };
  auto hand_made = std::make_shared<ob::CompoundStateSpace>();  // R3 x SO3, nested one deeper
  auto inner = std::make_shared<ob::CompoundStateSpace>();
  inner->addSubspace(std::make_shared<ob::RealVectorStateSpace>(3), 1.0);
  inner->addSubspace(std::make_shared<ob::SO3StateSpace>(), 1.0);
  hand_made->addSubspace(inner, 1.0);
  const std::vector<Case> cases = {
      {kProblems + "wall_hole.cfg", hand_made},
      {kProblems + "maze_planar.cfg", std::make_shared<ob::DubinsStateSpace>()},  // a subclass of SE2
      {kScenarios[0], nncd::make_ompl_problem_space(problem(kScenarios[0]))},
      {"hypercube:d=4,mu=0.25", nncd::make_ompl_problem_space(problem("hypercube:d=4,mu=0.25"))},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.problem);
    const nncd::Problem& p = problem(c.problem);
    set_translation_bounds(*c.space, p);
    const auto si = std::make_shared<ob::SpaceInformation>(c.space);
    const auto checker = nncd::use_nncd_collision_checker(si, p);
    si->setup();
    const std::unique_ptr<nncd::Checker> direct = p.make_checker();
    std::vector<ob::State*> states = sample(*si, *c.space, 300);
    std::vector<double> x(static_cast<std::size_t>(p.state_size()));
    int valid = 0;
    for (const ob::State* s : states) {
      checker->to_nncd(s, x.data());
      EXPECT_EQ(x, values_of(*c.space, s));
      const bool got = si->isValid(s);
      EXPECT_EQ(got, direct->valid(x.data()));  // in bounds: the checker's answer
      valid += got;
    }
    EXPECT_GT(valid, 0);
    EXPECT_LT(valid, 300);
    free_states(*si, states);
  }
}

// The message of the InputError that f() throws.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const nncd::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

TEST(OmplSceneValidityChecker, LayoutMismatchThrowsNamingWhatWasExpected) {
  const auto expect_mismatch = [](const nncd::Problem& p, const ob::StateSpacePtr& space,
                                  const std::vector<std::string>& parts) {
    const auto si = std::make_shared<ob::SpaceInformation>(space);
    const ob::StateValidityCheckerPtr before = si->getStateValidityChecker();
    const std::string message = input_error([&] { nncd::use_nncd_collision_checker(si, p); });
    for (const std::string& part : parts)
      EXPECT_NE(message.find(part), std::string::npos) << part << " in: " << message;
    EXPECT_EQ(si->getStateValidityChecker(), before);  // nothing installed
  };
  const nncd::Problem& wall = problem(kProblems + "wall_hole.cfg");
  const nncd::Problem& cubicles = problem(kScenarios[0]);
  const nncd::Problem& polygons = problem(kScenarios[1]);
  expect_mismatch(wall, std::make_shared<ob::SE2StateSpace>(),
                  {"does not match problem '" + wall.name + "'",
                   "expected SE3 (1 SE(3) robot, x,y,z,qx,qy,qz,qw: R3 x SO3)", "got SE2:1,0.5 (R2 x SO2)"});
  expect_mismatch(cubicles, std::make_shared<ob::SE3StateSpace>(),
                  {"expected SE3^2 (2 SE(3) robots, x,y,z,qx,qy,qz,qw each: R3 x SO3 x R3 x SO3)", "got SE3"});
  expect_mismatch(polygons, nncd::make_ompl_problem_space(cubicles),
                  {"expected SE2^2 (2 SE(2) robots", "got SE3:1,1^2 (R3 x SO3 x R3 x SO3)"});
  expect_mismatch(wall, std::make_shared<ob::RealVectorStateSpace>(7), {"expected SE3", "got R7"});
  expect_mismatch(problem("hypercube:d=4,mu=0.25"), std::make_shared<ob::RealVectorStateSpace>(3),
                  {"expected R4", "got R3"});
  auto discrete = std::make_shared<ob::CompoundStateSpace>();
  discrete->addSubspace(std::make_shared<ob::SE3StateSpace>(), 1.0);
  discrete->addSubspace(std::make_shared<ob::DiscreteStateSpace>(0, 3), 1.0);
  expect_mismatch(wall, discrete, {"got R3 x SO3 x '" + discrete->getSubspace(1)->getName() + "' (not readable)"});

  // A checker of another layout.
  const auto si = make_si(wall);
  const std::string message = input_error(
      [&] { nncd::use_nncd_collision_checker(si, wall, std::shared_ptr<nncd::Checker>(polygons.make_checker())); });
  EXPECT_NE(message.find("takes 6 values per state"), std::string::npos) << message;
  EXPECT_NE(message.find("has 7"), std::string::npos) << message;
}

}  // namespace
