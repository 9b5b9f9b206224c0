// Per-motion margins (local/motion_sweep.hpp): what each robot sweeps per
// segment, and that the local planner with them never passes a motion that
// a check a hundred times finer finds in collision, on one and two robots,
// planar and spatial, with FCL and libccd, and on the hypercube; and that
// they pass motions one uniform margin refuses.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "nncd/collision/ccd_checker.hpp"
#include "nncd/collision/fcl_checker.hpp"
#include "nncd/collision/hypercube_checker.hpp"
#include "nncd/local/discrete_motion.hpp"
#include "nncd/local/inflation.hpp"
#include "nncd/local/motion_sweep.hpp"
#include "nncd/space/euclidean.hpp"
#include "nncd/space/power.hpp"
#include "nncd/space/se2.hpp"
#include "nncd/space/se3.hpp"
#include "scene_fixtures.hpp"

namespace nncd {
namespace {

Scene one_box_robot(PoseKind pose) {
  Scene scene;
  scene.pose = pose;
  Geometry robot;
  robot.add_box(Vec3(-3, -4, 0), Vec3(3, 4, 0));  // corners at radius 5
  scene.robots.push_back(std::move(robot));
  return scene;
}

TEST(MotionSweep, TranslationPlusRadiusTimesTurnPerSegment) {
  const MotionSweep spatial = MotionSweep::of_scene(one_box_robot(PoseKind::kSpatial));
  const double turn = 0.6, h = turn / 2;
  const double a[7] = {0, 0, 0, 0, 0, 0, 1};
  const double b[7] = {3, 4, 0, 0, 0, std::sin(h), std::cos(h)};  // 5 units and a 0.6 rad turn
  double w = 0;
  spatial.segment_sweep(a, b, 4, &w);
  EXPECT_NEAR(w, (5.0 + 5.0 * turn) / 4, 1e-7);
  // -q is the same rotation: slerp takes the shorter arc, and so does the sweep.
  const double flipped[7] = {0, 0, 0, -0.0, -0.0, -std::sin(h), -std::cos(h)};
  spatial.segment_sweep(a, flipped, 1, &w);
  EXPECT_NEAR(w, 5.0 * turn, 1e-7);

  // SE(2): the shorter way round, across the seam.
  const MotionSweep planar = MotionSweep::of_scene(one_box_robot(PoseKind::kPlanar));
  const double p[3] = {1, 1, 3.0}, q[3] = {1, 1, -3.0};
  planar.segment_sweep(p, q, 2, &w);
  EXPECT_NEAR(w, 5.0 * (2 * std::numbers::pi - 6.0) / 2, 1e-7);

  // The point robot: the Euclidean distance.
  const MotionSweep point = MotionSweep::of_point(3);
  const double x[3] = {0, 0, 0}, y[3] = {1, 2, 2};
  point.segment_sweep(x, y, 3, &w);
  EXPECT_NEAR(w, 1.0, 1e-7);
  EXPECT_THROW(point.segment_sweep(x, y, 0, &w), std::invalid_argument);
  EXPECT_THROW(MotionSweep::of_point(0), std::invalid_argument);

  // Two robots, each its own.
  Scene two = one_box_robot(PoseKind::kPlanar);
  Geometry small;
  small.add_box(Vec3(-1, 0, 0), Vec3(1, 0, 0));
  two.robots.push_back(std::move(small));
  const MotionSweep both = MotionSweep::of_scene(two);
  ASSERT_EQ(both.robot_count(), 2);
  const double s[6] = {0, 0, 0, 5, 5, 0}, t[6] = {0, 0, 1, 8, 9, 0};
  double ws[2];
  both.segment_sweep(s, t, 1, ws);
  EXPECT_NEAR(ws[0], 5.0, 1e-7);
  EXPECT_NEAR(ws[1], 5.0, 1e-7);
}

// The bound holds vertex by vertex: along random motions no robot vertex
// moves farther between two consecutive states of a fine sampling than the
// sweep per segment allows for that sampling, and some come within 20% of it.
TEST(MotionSweep, BoundsEveryVertexAlongTheInterpolation) {
  for (const Scene& scene : {test::spatial_scene(2, 0, 7), test::planar_scene(2, 0, 8)}) {
    const MotionSweep sweep = MotionSweep::of_scene(scene);
    const std::vector<double> poses = test::random_poses(scene, 200, 9, 0.0);
    const auto n = static_cast<std::size_t>(scene.state_size());
    const auto check = [&](const auto& space) {
      double tightest = 0.0;
      std::vector<double> s0(n), s1(n), w(2);
      constexpr int kSteps = 64;
      for (std::size_t m = 0; m + 1 < 200; m += 2) {
        const double* a = &poses[m * n];
        const double* b = &poses[(m + 1) * n];
        sweep.segment_sweep(a, b, kSteps, w.data());
        for (int k = 0; k < kSteps; ++k) {
          space.interpolate(a, b, double(k) / kSteps, s0.data());
          space.interpolate(a, b, double(k + 1) / kSteps, s1.data());
          for (int r = 0; r < 2; ++r) {
            const Eigen::Isometry3d p0 = scene.robot_pose(s0.data(), r), p1 = scene.robot_pose(s1.data(), r);
            for (const Vec3& v : scene.robots[r].mesh.vertices) {
              const double moved = (p1 * v - p0 * v).norm();
              ASSERT_LE(moved, w[r] * (1 + 1e-6) + 1e-12) << "motion " << m << ", segment " << k;
              tightest = std::max(tightest, moved / w[r]);
            }
          }
        }
      }
      EXPECT_GT(tightest, 0.8);
    };
    if (scene.pose == PoseKind::kPlanar) {
      check(Power<SE2>(make_se2(), 2));
    } else {
      check(Power<SE3>(make_se3(), 2));
    }
  }
}

// Motions a short way from valid states: every one the coarse check with
// per-motion margins passes is valid checked a hundred times finer (no false
// "valid"); the same coarse check without margins passes some invalid ones
// (the test can fail); and the margins pass more motions than the one
// uniform margin of the same resolution (resolution_inflation_margin).
template <class S, class C>
void expect_sweep_keeps_coarse_checks_safe(const Scene& scene, const S& space, C& thin, C& fat, std::uint64_t seed) {
  constexpr double kCoarse = 0.05;
  const MotionSweep sweep = MotionSweep::of_scene(scene);
  DiscreteMotionValidator swept_lp(space, thin, MotionSpacing::resolution(kCoarse), &sweep);
  DiscreteMotionValidator fine_lp(space, thin, MotionSpacing::resolution(kCoarse / 100));
  DiscreteMotionValidator unsafe_lp(space, thin, MotionSpacing::resolution(kCoarse));
  DiscreteMotionValidator uniform_lp(space, fat, MotionSpacing::resolution(kCoarse));
  const auto n = static_cast<std::size_t>(space.state_size());
  const std::vector<double> poses = test::random_poses(scene, 4000, seed, 0.0);
  int swept = 0, uniform = 0, missed = 0;
  std::vector<double> near(n);
  for (std::size_t i = 0; i + 1 < 4000; i += 2) {
    const double* a = &poses[i * n];
    space.interpolate(a, &poses[(i + 1) * n], 0.08, near.data());  // short motions, so that many are valid
    if (!thin.valid(a)) continue;
    const bool truth = fine_lp.valid_motion(a, near.data());
    missed += unsafe_lp.valid_motion(a, near.data()) && !truth;
    uniform += fat.valid(a) && uniform_lp.valid_motion(a, near.data());
    if (swept_lp.valid_motion(a, near.data())) {
      ++swept;
      ASSERT_TRUE(truth) << "motion " << i;
    }
    // The checker's own margin is back after every motion.
    ASSERT_EQ(thin.valid(a), true);
  }
  EXPECT_GT(swept, 50);
  EXPECT_GT(missed, 0);
  EXPECT_GT(swept, uniform);
  EXPECT_GT(swept_lp.stats().largest_margin, 0.0);
}

template <class S>
void expect_fcl_sweep_safe(const Scene& scene, const S& space, std::uint64_t seed) {
  const Vec3 lo = scene.bounds.min(), hi = scene.bounds.max();
  const double extent = scene.pose == PoseKind::kPlanar ? (hi - lo).head<2>().norm() : (hi - lo).norm();
  CheckerOptions inflated;
  inflated.margin = resolution_inflation_margin(scene, 0.05, extent);
  FclChecker thin(scene), fat(scene, inflated);
  expect_sweep_keeps_coarse_checks_safe(scene, space, thin, fat, seed);
}

TEST(MotionSweep, FclCoarseChecksWithSweepMarginsAreSafe) {
  {
    SCOPED_TRACE("SE(3)");
    const Scene scene = test::spatial_scene(1, 25, 63);
    SE3 se3 = make_se3();
    se3.part<0>().set_bounds({0, 0, 0}, {10, 10, 10});
    expect_fcl_sweep_safe(scene, se3, 65);
  }
  {
    SCOPED_TRACE("SE(2)");
    const Scene scene = test::planar_scene(1, 25, 64);
    SE2 se2 = make_se2();
    se2.part<0>().set_bounds({0, 0}, {10, 10});
    expect_fcl_sweep_safe(scene, se2, 66);
  }
  {
    SCOPED_TRACE("SE(3)^2, robot against robot");
    const Scene scene = test::spatial_scene(2, 12, 67);
    SE3 se3 = make_se3();
    se3.part<0>().set_bounds({0, 0, 0}, {10, 10, 10});
    expect_fcl_sweep_safe(scene, Power<SE3>(se3, 2), 68);
  }
}

TEST(MotionSweep, CcdCoarseChecksWithSweepMarginsAreSafe) {
  const Scene scene = test::planar_scene(2, 20, 69);
  SE2 se2 = make_se2();
  se2.part<0>().set_bounds({0, 0}, {10, 10});
  CheckerOptions inflated;
  inflated.margin = resolution_inflation_margin(scene, 0.05, std::sqrt(200.0));
  CcdChecker thin(scene, CcdAlgorithm::kGjk), fat(scene, CcdAlgorithm::kGjk, inflated);
  expect_sweep_keeps_coarse_checks_safe(scene, Power<SE2>(se2, 2), thin, fat, 70);
}

// The hypercube's point robot: a motion that cuts the obstacle's corner
// between its checked states passes without the sweep and is refused with
// it; one well clear of the obstacle passes both.
TEST(MotionSweep, HypercubePointRobotCannotCutACorner) {
  HypercubeWorld world;
  world.dimension = 2;
  world.lower = 0.4;
  world.upper = 0.6;
  HypercubeChecker checker(world);
  RealVector square(2);
  const MotionSweep sweep = MotionSweep::of_point(2);
  DiscreteMotionValidator swept(square, checker, MotionSpacing::step(0.3), &sweep);
  DiscreteMotionValidator plain(square, checker, MotionSpacing::step(0.3));
  // y = x + 0.15 crosses the box's corner near (0.42, 0.57); its checked
  // states at 1/4, 1/2, 3/4 and 1 are outside.
  const double a[2] = {0.1, 0.25}, b[2] = {0.85, 1.0};
  ASSERT_EQ(plain.segment_count(a, b), 4);
  const double inside[2] = {0.42, 0.57};
  ASSERT_FALSE(checker.valid(inside));
  EXPECT_TRUE(plain.valid_motion(a, b));
  EXPECT_FALSE(swept.valid_motion(a, b));
  // 0.3 from the box, checked in three segments of 0.267: passes.
  const double c[2] = {0.1, 0.9}, d[2] = {0.9, 0.9};
  EXPECT_TRUE(swept.valid_motion(c, d));
  EXPECT_NEAR(swept.stats().largest_margin, 0.8 / 3, 1e-6);  // 1/3 and 2/3 each cover a segment to an end
  // The construction margin is back: a state 0.01 from the box is valid.
  const double close[2] = {0.5, 0.61};
  EXPECT_TRUE(checker.valid(close));
}

}  // namespace
}  // namespace nncd
