// The local planner: OMPL's check order and counts, STEP and resolution
// spacing, labels, and inflation that makes a coarse resolution safe.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "nncd/collision/fcl_checker.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/local/inflation.hpp"
#include "nncd/space/euclidean.hpp"
#include "nncd/space/power.hpp"
#include "nncd/space/se2.hpp"
#include "nncd/space/se3.hpp"
#include "scene_fixtures.hpp"

namespace nncd {
namespace {

// Records every state it is asked about; invalid past `wall` on axis 0.
struct RecordingChecker {
  double wall = 1e300;
  std::vector<double> seen;
  bool valid(const double* s) {
    seen.push_back(s[0]);
    return s[0] < wall;
  }
};

TEST(DiscreteMotionValidator, ChecksTheEndThenBisectsBreadthFirstAsOmpl) {
  RealVector line(1);
  RecordingChecker checker;
  DiscreteMotionValidator lp(line, checker, MotionSpacing::step(0.1));
  const double a = 0.0, b = 1.0;
  EXPECT_EQ(lp.segment_count(&a, &b), 10);
  EXPECT_TRUE(lp.valid_motion(&a, &b));
  // OMPL: s2, then the queue (1, 9) -> 5, (1, 4) -> 2, (6, 9) -> 7, ...
  const std::vector<double> expected = {1.0, 0.5, 0.2, 0.7, 0.1, 0.3, 0.6, 0.8, 0.4, 0.9};
  ASSERT_EQ(checker.seen.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(checker.seen[i], expected[i], 1e-12) << i;
  EXPECT_EQ(lp.stats().cd_calls[0], 10u);
  EXPECT_EQ(lp.stats().motions[0], 1u);
  EXPECT_EQ(lp.stats().invalid[0], 0u);
}

TEST(DiscreteMotionValidator, StopsAtTheFirstInvalidState) {
  RealVector line(1);
  RecordingChecker checker;
  checker.wall = 0.65;  // 0.7, 0.8, 0.9, 1.0 are invalid
  DiscreteMotionValidator lp(line, checker, MotionSpacing::step(0.1));
  const double a = 0.0, b = 0.6, c = 1.0;
  EXPECT_TRUE(lp.valid_motion(&a, &b, MotionLabel::kA));
  checker.seen.clear();
  EXPECT_FALSE(lp.valid_motion(&a, &c, MotionLabel::kB));
  EXPECT_EQ(checker.seen, std::vector<double>{1.0});  // the end state first
  checker.wall = 0.75;
  checker.seen.clear();
  EXPECT_FALSE(lp.valid_motion(&a, &c, MotionLabel::kB));
  ASSERT_EQ(checker.seen.size(), 1u);
  checker.wall = 1.5;
  EXPECT_TRUE(lp.valid_motion(&a, &c));
  checker.wall = 0.15;  // 0.2 is the third state checked
  checker.seen.clear();
  EXPECT_FALSE(lp.valid_motion(&a, &c));
  EXPECT_EQ(checker.seen.size(), 1u);  // 1.0 already fails: end first
  EXPECT_EQ(lp.stats().motions[1], 1u);
  EXPECT_EQ(lp.stats().motions[2], 2u);
  EXPECT_EQ(lp.stats().invalid[2], 2u);
  EXPECT_EQ(lp.stats().cd_calls[1], 6u);  // 0.6 in 6 segments of 0.1
  EXPECT_EQ(lp.stats().total_motions(), 5u);
}

TEST(DiscreteMotionValidator, InteriorFailureIsFoundInBisectionOrder) {
  RealVector line(1);
  struct Hole {
    std::vector<double> seen;
    bool valid(const double* s) {
      seen.push_back(s[0]);
      return !(s[0] > 0.25 && s[0] < 0.35);  // only 0.3 is invalid
    }
  } checker;
  DiscreteMotionValidator lp(line, checker, MotionSpacing::step(0.1));
  const double a = 0.0, b = 1.0;
  EXPECT_FALSE(lp.valid_motion(&a, &b));
  const std::vector<double> expected = {1.0, 0.5, 0.2, 0.7, 0.1, 0.3};
  ASSERT_EQ(checker.seen.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(checker.seen[i], expected[i], 1e-12);
}

TEST(DiscreteMotionValidator, ResolutionIsAFractionOfTheExtent) {
  RealVector square(2);  // extent sqrt(2)
  RecordingChecker checker;
  DiscreteMotionValidator lp(square, checker, MotionSpacing::resolution(0.01));
  EXPECT_DOUBLE_EQ(lp.segment_length(), 0.01 * std::sqrt(2.0));
  const double a[2] = {0, 0}, b[2] = {1, 1};
  EXPECT_EQ(lp.segment_count(a, b), 100);
  EXPECT_TRUE(lp.valid_motion(a, b));
  EXPECT_EQ(checker.seen.size(), 100u);  // states 1..100 of 100, each once
  std::vector<double> sorted = checker.seen;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 100; ++i) EXPECT_NEAR(sorted[i], (i + 1) / 100.0, 1e-12);
  // The same state: only the end is checked.
  checker.seen.clear();
  EXPECT_TRUE(lp.valid_motion(a, a));
  EXPECT_EQ(checker.seen.size(), 1u);
  EXPECT_THROW(DiscreteMotionValidator(square, checker, MotionSpacing::step(0.0)), std::invalid_argument);
}

// Under a resolution, OMPL's CompoundStateSpace::validSegmentCount: the
// largest count of the components, each its own distance over f times its
// own extent. A turn is checked at the rotation's resolution in a large
// workspace (one count from the weighted sum would check a 0.6 rad turn of
// a 100-unit world at its ends alone); a single-atom space and a STEP keep
// the one count of the whole distance.
TEST(DiscreteMotionValidator, ResolutionCountsEveryAtomAsOmplsCompoundSpaces) {
  auto se3 = make_se3();
  se3.part<0>().set_bounds({0, 0, 0}, {60, 80, 1e-9});  // translation extent 100
  RecordingChecker checker;
  DiscreteMotionValidator lp(se3, checker, MotionSpacing::resolution(0.01));
  const double rot = 0.3;  // SO(3) distance acos|q1.q2|: half the turn angle
  const double a[7] = {10, 10, 0, 0, 0, 0, 1};
  const double turned[7] = {10, 10, 0, 0, 0, std::sin(rot), std::cos(rot)};
  EXPECT_EQ(lp.segment_count(a, turned), static_cast<int>(std::ceil(rot / (0.01 * std::numbers::pi / 2))));  // 20
  const double moved[7] = {40, 50, 0, 0, 0, 0, 1};  // 50 units: half the extent
  EXPECT_EQ(lp.segment_count(a, moved), 50);
  const double both[7] = {40, 50, 0, 0, 0, std::sin(rot), std::cos(rot)};
  EXPECT_EQ(lp.segment_count(a, both), 50);
  EXPECT_TRUE(lp.valid_motion(a, turned));
  EXPECT_EQ(checker.seen.size(), 20u);
  // The weighted sum's single count would be ceil(0.3 / (0.01 x (100 + pi/2))) = 1.
  DiscreteMotionValidator by_step(se3, checker, MotionSpacing::step(0.01 * se3.extent()));
  EXPECT_EQ(by_step.segment_count(a, turned), 1);
  // Two robots: the largest count of the four atoms.
  Power<SE3> two(se3, 2);
  DiscreteMotionValidator lp2(two, checker, MotionSpacing::resolution(0.01));
  double a2[14], b2[14];
  std::copy(a, a + 7, a2), std::copy(a, a + 7, a2 + 7);
  std::copy(moved, moved + 7, b2), std::copy(turned, turned + 7, b2 + 7);
  EXPECT_EQ(lp2.segment_count(a2, b2), 50);
  std::copy(a, a + 7, b2);
  EXPECT_EQ(lp2.segment_count(a2, b2), 20);
  // SE(2): the angle's extent is pi.
  SE2 se2 = make_se2();
  se2.part<0>().set_bounds({0, 0}, {60, 80});
  DiscreteMotionValidator lp_planar(se2, checker, MotionSpacing::resolution(0.01));
  const double p[3] = {1, 1, 0}, q[3] = {1, 1, 0.5};
  EXPECT_EQ(lp_planar.segment_count(p, q), static_cast<int>(std::ceil(0.5 / (0.01 * std::numbers::pi))));
}

// L bounds the displacement of every robot vertex per unit of distance, and
// is reached within a factor of 2 by some motion.
TEST(Inflation, DisplacementPerDistanceBoundsEveryVertex) {
  for (const Scene& scene : {test::spatial_scene(2, 0, 3), test::planar_scene(2, 0, 4)}) {
    const bool planar = scene.pose == PoseKind::kPlanar;
    const double wt = 1.0, wr = planar ? 0.5 : 1.0, wp = 2.0;
    const double l = displacement_per_distance(scene, wt, wr, wp);
    const std::vector<double> poses = test::random_poses(scene, 400, 5, 0.0);
    double seen = 0.0;
    const int n = scene.state_size();
    for (int i = 0; i + 1 < 400; ++i) {
      const double* a = &poses[i * n];
      const double* b = &poses[(i + 1) * n];
      double dist = 0.0;
      double moved = 0.0;
      for (int r = 0; r < scene.robot_count(); ++r) {
        const double* pa = a + r * scene.pose_size();
        const double* pb = b + r * scene.pose_size();
        if (planar) {
          dist += wt * std::hypot(pa[0] - pb[0], pa[1] - pb[1]) + wr * std::abs(wrap_angle(pa[2] - pb[2]));
        } else {
          const double dot = std::abs(pa[3] * pb[3] + pa[4] * pb[4] + pa[5] * pb[5] + pa[6] * pb[6]);
          dist += wt * std::sqrt(std::pow(pa[0] - pb[0], 2) + std::pow(pa[1] - pb[1], 2) + std::pow(pa[2] - pb[2], 2)) +
                  wr * std::acos(std::min(1.0, dot));
        }
        const Eigen::Isometry3d ta = scene.robot_pose(a, r), tb = scene.robot_pose(b, r);
        for (const Vec3& v : scene.robots[r].mesh.vertices) moved = std::max(moved, (ta * v - tb * v).norm());
      }
      dist *= wp;
      // One robot's vertex moves at most L times the whole distance.
      EXPECT_LE(moved, l * dist * (1 + 1e-9));
      seen = std::max(seen, moved / dist);
    }
    EXPECT_GT(seen, 0.25 * l);
  }
}

// Motions a short way from valid states of `scene`: each one the coarse
// check of the inflated robots passes is valid for the real robots checked
// at `fine` (no false "valid"), and without the inflation the same coarse
// check does pass some invalid ones (the test can fail).
template <class S>
void expect_inflation_keeps_coarse_checks_safe(const Scene& scene, const S& space, double margin, MotionSpacing coarse,
                                               MotionSpacing fine, std::uint64_t seed) {
  CheckerOptions inflated;
  inflated.margin = margin;
  FclChecker fat(scene, inflated), thin(scene);
  DiscreteMotionValidator coarse_lp(space, fat, coarse);
  DiscreteMotionValidator fine_lp(space, thin, fine);
  DiscreteMotionValidator unsafe_lp(space, thin, coarse);
  const auto n = static_cast<std::size_t>(space.state_size());
  const std::vector<double> poses = test::random_poses(scene, 3000, seed, 0.0);
  int valid = 0, missed = 0;
  std::vector<double> near(n);
  for (std::size_t i = 0; i + 1 < 3000; i += 2) {
    const double* a = &poses[i * n];
    const double* b = &poses[(i + 1) * n];
    space.interpolate(a, b, 0.08, near.data());  // short motions, so that many are valid
    if (!thin.valid(a)) continue;
    const bool truth = fine_lp.valid_motion(a, near.data());
    missed += unsafe_lp.valid_motion(a, near.data()) && !truth;
    if (!fat.valid(a)) continue;
    if (coarse_lp.valid_motion(a, near.data())) {
      ++valid;
      ASSERT_TRUE(truth) << "motion " << i;
    }
  }
  EXPECT_GT(valid, 50);
  EXPECT_GT(missed, 0);
}

// A coarse STEP with the robots inflated by inflation_margin() is never
// less safe than a very fine check of the real robots.
TEST(Inflation, InflatedCoarseChecksAreSafe) {
  const Scene scene = test::spatial_scene(1, 25, 61);
  auto bounded = make_se3();
  bounded.part<0>().set_bounds({0, 0, 0}, {10, 10, 10});
  const SE3& se3 = bounded;
  const double coarse = 0.05 * se3.extent();  // 5%: far coarser than OMPL's 1%
  expect_inflation_keeps_coarse_checks_safe(scene, se3,
                                            inflation_margin(displacement_per_distance(scene, 1.0, 1.0), coarse),
                                            MotionSpacing::step(coarse), MotionSpacing::step(coarse / 100), 62);
}

// The same at a coarse resolution, each atom divided at its own (as OMPL
// does): resolution_inflation_margin() keeps every motion the coarse check
// passes valid for the real robots checked a hundred times finer, and is far
// below the metric's worst case in a large workspace.
TEST(Inflation, ResolutionMarginKeepsCoarseChecksSafe) {
  constexpr double kCoarse = 0.05;
  for (const Scene& scene : {test::spatial_scene(1, 25, 63), test::planar_scene(1, 25, 64)}) {
    const Vec3 lo = scene.bounds.min(), hi = scene.bounds.max();
    const auto check = [&](const auto& space, double translation_extent, double rotation_weight) {
      const double margin = resolution_inflation_margin(scene, kCoarse, translation_extent);
      EXPECT_LT(margin,
                inflation_margin(displacement_per_distance(scene, 1.0, rotation_weight), kCoarse * space.extent()));
      expect_inflation_keeps_coarse_checks_safe(scene, space, margin, MotionSpacing::resolution(kCoarse),
                                                MotionSpacing::resolution(kCoarse / 100), 65);
    };
    if (scene.pose == PoseKind::kPlanar) {
      SCOPED_TRACE("SE(2)");
      SE2 se2 = make_se2();
      se2.part<0>().set_bounds({lo.x(), lo.y()}, {hi.x(), hi.y()});
      check(se2, (hi - lo).head<2>().norm(), 0.5);
    } else {
      SCOPED_TRACE("SE(3)");
      SE3 se3 = make_se3();
      se3.part<0>().set_bounds({lo.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), hi.z()});
      check(se3, (hi - lo).norm(), 1.0);
    }
  }
}

}  // namespace
}  // namespace nncd
