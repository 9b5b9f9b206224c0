// The solid checkers (analytic boxes, libccd GJK and MPR) and the hypercube
// checker: known-answer poses on hand-made scenes, bounds, inflation,
// counters, no allocation in valid(), and the three solid checkers against
// each other on thousands of random poses.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "alloc_counter.hpp"
#include "nncd/collision/box_checker.hpp"
#include "nncd/collision/ccd_checker.hpp"
#include "nncd/collision/checker.hpp"
#include "nncd/collision/hypercube_checker.hpp"
#include "nncd/core/error.hpp"
#include "nncd/core/rng.hpp"

namespace nncd {
namespace {

using Quat = Eigen::Quaterniond;
constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------- helpers

using State = std::vector<double>;

State se3(const Vec3& p, const Quat& q = Quat::Identity()) { return {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}; }
State se2(double x, double y, double theta) { return {x, y, theta}; }
State join(State a, const State& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

Quat axis_angle(double angle, const Vec3& axis) { return Quat(Eigen::AngleAxisd(angle, axis.normalized())); }

Quat random_rotation(Rng& rng) {
  Quat q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  return q;
}

Geometry boxes_body(const std::vector<std::pair<Vec3, Vec3>>& boxes) {
  Geometry g;
  for (const auto& [lo, hi] : boxes) g.add_box(lo, hi);
  return g;
}

Geometry cube(double half) { return boxes_body({{Vec3::Constant(-half), Vec3::Constant(half)}}); }

Scene spatial_scene(Geometry world, std::vector<Geometry> robots, double extent = 10.0) {
  Scene s;
  s.pose = PoseKind::kSpatial;
  s.obstacles = std::move(world);
  s.robots = std::move(robots);
  s.bounds = Eigen::AlignedBox3d(Vec3::Constant(-extent), Vec3::Constant(extent));
  return s;
}

Scene planar_scene(Geometry world, std::vector<Geometry> robots, double extent = 10.0) {
  Scene s = spatial_scene(std::move(world), std::move(robots), extent);
  s.pose = PoseKind::kPlanar;
  return s;
}

// The three solid checkers of one scene.
struct Solids {
  BoxChecker box;
  CcdChecker gjk;
  CcdChecker mpr;
  Solids(const Scene& scene, const CheckerOptions& options = {})
      : box(scene, options), gjk(scene, CcdAlgorithm::kGjk, options), mpr(scene, CcdAlgorithm::kMpr, options) {}
  std::vector<Checker*> all() { return {&box, &gjk, &mpr}; }
};

// Every checker in `checkers` must answer `expected`.
void expect_all(const std::vector<Checker*>& checkers, const State& state, bool expected, const std::string& what) {
  for (Checker* c : checkers) {
    ASSERT_EQ(static_cast<int>(state.size()), c->state_size()) << what;
    EXPECT_EQ(c->valid(state.data()), expected) << c->name() << ": " << what;
  }
}

// Gap `gap` (positive: apart, negative: overlapping) on both sides of contact.
constexpr double kGap = 1e-6;

// ---------------------------------------------------------------- names

TEST(BvKindNames, NamesRoundTripAndParseIgnoresCase) {
  for (BvKind kind : {BvKind::kOBBRSS, BvKind::kOBB, BvKind::kRSS, BvKind::kAABB, BvKind::kKIOS})
    EXPECT_EQ(parse_bv_kind(bv_kind_name(kind)), kind);
  EXPECT_EQ(bv_kind_name(BvKind::kOBBRSS), "OBBRSS");
  EXPECT_EQ(bv_kind_name(BvKind::kKIOS), "kIOS");
  EXPECT_EQ(parse_bv_kind("obbrss"), BvKind::kOBBRSS);
  EXPECT_EQ(parse_bv_kind("KIOS"), BvKind::kKIOS);
  EXPECT_EQ(parse_bv_kind("aabb"), BvKind::kAABB);
  EXPECT_EQ(parse_bv_kind("Rss"), BvKind::kRSS);
  EXPECT_EQ(parse_bv_kind("obb"), BvKind::kOBB);
}

TEST(BvKindNames, UnknownNameListsTheValidOnes) {
  try {
    parse_bv_kind("OBBX");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'OBBX'"), std::string::npos) << what;
    for (const char* name : {"OBBRSS", "OBB", "RSS", "AABB", "kIOS"}) EXPECT_NE(what.find(name), std::string::npos);
  }
  EXPECT_THROW(parse_bv_kind(""), InputError);
}

// ---------------------------------------------------------------- construction

TEST(SolidCheckers, NamesAndStateSizes) {
  Scene s = spatial_scene(cube(1.0), {cube(0.5), cube(0.5)});
  Solids c(s);
  EXPECT_EQ(c.box.name(), "box");
  EXPECT_EQ(c.gjk.name(), "ccd_gjk");
  EXPECT_EQ(c.mpr.name(), "ccd_mpr");
  EXPECT_EQ(c.gjk.algorithm(), CcdAlgorithm::kGjk);
  EXPECT_EQ(c.mpr.algorithm(), CcdAlgorithm::kMpr);
  for (Checker* k : c.all()) EXPECT_EQ(k->state_size(), 14);
  Scene p = planar_scene(cube(1.0), {cube(0.5), cube(0.5), cube(0.5)});
  Solids cp(p);
  for (Checker* k : cp.all()) EXPECT_EQ(k->state_size(), 9);
}

std::string error_of(auto&& make) {
  try {
    make();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(SolidCheckers, RejectScenesWithoutTheirRepresentation) {
  // A mesh world: neither boxes nor hulls.
  Geometry mesh_world;
  mesh_world.add_mesh(box_mesh(Vec3::Zero(), Vec3::Ones()));
  Scene s = spatial_scene(mesh_world, {cube(0.5)});
  EXPECT_NE(error_of([&] { BoxChecker c(s); }).find("world"), std::string::npos);
  EXPECT_NE(error_of([&] { CcdChecker c(s, CcdAlgorithm::kGjk); }).find("world"), std::string::npos);

  // Robot 1 is a mesh; robot 0 is fine.
  Geometry mesh_robot;
  mesh_robot.add_mesh(box_mesh(Vec3::Zero(), Vec3::Ones()));
  Scene r = spatial_scene(cube(1.0), {cube(0.5), mesh_robot});
  EXPECT_NE(error_of([&] { BoxChecker c(r); }).find("robot 1"), std::string::npos);
  EXPECT_NE(error_of([&] { CcdChecker c(r, CcdAlgorithm::kMpr); }).find("robot 1"), std::string::npos);

  // A triangular prism is convex but not a box.
  Geometry prism;
  prism.add_convex_prism({{0, 0}, {1, 0}, {0, 1}}, 0.0, 1.0);
  Scene t = spatial_scene(prism, {cube(0.5)});
  EXPECT_NE(error_of([&] { BoxChecker c(t); }).find("world"), std::string::npos);
  EXPECT_NO_THROW(CcdChecker(t, CcdAlgorithm::kGjk));

  // A robot with nothing in it.
  Scene e = spatial_scene(cube(1.0), {Geometry{}});
  EXPECT_NE(error_of([&] { BoxChecker c(e); }).find("robot 0"), std::string::npos);
  EXPECT_NE(error_of([&] { CcdChecker c(e, CcdAlgorithm::kGjk); }).find("robot 0"), std::string::npos);

  // An empty world is fine.
  Scene w = spatial_scene(Geometry{}, {cube(0.5)});
  Solids ok(w);
  expect_all(ok.all(), se3(Vec3::Zero()), true, "empty world");
}

TEST(SolidCheckers, RejectBadMargins) {
  Scene s = spatial_scene(cube(1.0), {cube(0.5)});
  for (double m : {-1e-3, kNaN, std::numeric_limits<double>::infinity()}) {
    CheckerOptions o;
    o.margin = m;
    EXPECT_THROW(BoxChecker(s, o), InputError);
    EXPECT_THROW(CcdChecker(s, CcdAlgorithm::kGjk, o), InputError);
    EXPECT_THROW(HypercubeChecker(HypercubeWorld{}, o), InputError);
  }
}

// ---------------------------------------------------------------- known answers

// World [0,1]^3, robot a cube of half 0.5 (so its centre at 1.5 touches x = 1).
TEST(SolidCheckers, BoxFacesEdgesAndCorners) {
  Solids c(spatial_scene(boxes_body({{Vec3::Zero(), Vec3::Ones()}}), {cube(0.5)}));
  const auto at = [](double x, double y, double z) { return se3(Vec3(x, y, z)); };
  expect_all(c.all(), at(2.5, 0.5, 0.5), true, "far");
  expect_all(c.all(), at(0.5, 0.5, 0.5), false, "same place");
  for (double s : {+1.0, -1.0}) {
    const double g = 1.5 + s * kGap;  // centre coordinate that leaves gap s * kGap
    const bool free = s > 0;
    expect_all(c.all(), at(g, 0.5, 0.5), free, "face +x");
    expect_all(c.all(), at(1.0 - g, 0.5, 0.5), free, "face -x");
    expect_all(c.all(), at(0.5, 0.5, g), free, "face +z");
    expect_all(c.all(), at(g, g, 0.5), free, "edge +x+y");
    expect_all(c.all(), at(g, 1.0 - g, 0.5), free, "edge +x-y");
    expect_all(c.all(), at(g, g, g), free, "corner +++");
    expect_all(c.all(), at(1.0 - g, 1.0 - g, 1.0 - g), free, "corner ---");
    expect_all(c.all(), at(g, 1.0 - g, g), free, "corner +-+");
  }
  // Apart on one axis but overlapping on the others, and the reverse.
  expect_all(c.all(), at(1.5 + kGap, 1.4, 1.4), true, "apart in x only");
  expect_all(c.all(), at(1.4, 1.4, 1.5 - kGap), false, "overlapping on every axis");
}

// The robot's extent along -x under rotation R: sum_k h_k |R(0, k)|.
double x_extent(const Quat& q, const Vec3& half) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return half.x() * std::abs(r(0, 0)) + half.y() * std::abs(r(0, 1)) + half.z() * std::abs(r(0, 2));
}

TEST(SolidCheckers, RotatedBoxesNearTouchingOnBothSides) {
  // A wide wall x in [0, 1]; the robot's lowest-x vertex (or edge, or face)
  // meets its face x = 1 well inside the face.
  const Vec3 half(0.5, 0.3, 0.2);
  Solids c(spatial_scene(boxes_body({{Vec3(0, -5, -5), Vec3(1, 5, 5)}}), {boxes_body({{-half, half}})}));
  Rng rng(11);
  std::vector<Quat> rotations = {Quat::Identity(), axis_angle(kPi / 4, Vec3::UnitZ()),
                                 axis_angle(kPi / 4, Vec3(1, 1, 0)), axis_angle(1.0, Vec3(1, 2, 3)),
                                 axis_angle(kPi / 2, Vec3::UnitY())};
  for (int i = 0; i < 200; ++i) rotations.push_back(random_rotation(rng));
  for (const Quat& q : rotations) {
    const double e = x_extent(q, half);
    expect_all(c.all(), se3(Vec3(1.0 + e + kGap, 0.1, -0.2), q), true, "rotated, just apart");
    expect_all(c.all(), se3(Vec3(1.0 + e - kGap, 0.1, -0.2), q), false, "rotated, just touching");
  }
}

// A thin rod whose edge crosses the world cube's edge {y = 1, z = 1}: the
// only separating axis is the cross product of the two edges, (0, 1, 1).
TEST(SolidCheckers, EdgeEdgeContact) {
  const double w = 0.05, len = 1.0;
  const Vec3 half(w, len, w);
  Geometry rod = boxes_body({{-half, half}});
  // The rod's long axis runs along d = (0, 1, -1)/sqrt(2), across the cube's
  // edge, and it is rolled so that its edge (local (-1, *, -1)) leads along -n.
  const Vec3 n = Vec3(0, 1, 1).normalized(), d = Vec3(0, 1, -1).normalized();
  Eigen::Matrix3d frame;
  frame.col(0) = (n + Vec3::UnitX()) / std::sqrt(2.0);
  frame.col(1) = d;
  frame.col(2) = (n - Vec3::UnitX()) / std::sqrt(2.0);
  ASSERT_NEAR(frame.determinant(), 1.0, 1e-12);
  const Quat q(frame);
  const Vec3 p(0.5, 1.0, 1.0);             // on the cube's edge
  const double lead = w * std::sqrt(2.0);  // centre to leading edge along -n
  ASSERT_NEAR(
      w * std::abs(frame.col(0).dot(n)) + len * std::abs(frame.col(1).dot(n)) + w * std::abs(frame.col(2).dot(n)), lead,
      1e-12);

  Solids world(spatial_scene(boxes_body({{Vec3::Zero(), Vec3::Ones()}}), {rod}));
  // The rod against another robot too: robot 0 is the cube, robot 1 the rod,
  // and the reverse order.
  Solids pair01(spatial_scene(Geometry{}, {boxes_body({{Vec3::Zero(), Vec3::Ones()}}), rod}));
  Solids pair10(spatial_scene(Geometry{}, {rod, boxes_body({{Vec3::Zero(), Vec3::Ones()}})}));
  for (double s : {kGap, -kGap, 1e-3, -1e-3}) {
    const State rod_pose = se3(p + (s + lead) * n, q);
    const bool free = s > 0;
    expect_all(world.all(), rod_pose, free, "rod vs world edge, s = " + std::to_string(s));
    expect_all(pair01.all(), join(se3(Vec3::Zero()), rod_pose), free, "cube robot, rod robot");
    expect_all(pair10.all(), join(rod_pose, se3(Vec3::Zero())), free, "rod robot, cube robot");
  }
}

// Axis-aligned contacts, then the robot turned by tiny angles: nearly
// parallel edges must not invent (or lose) a separation.
TEST(SolidCheckers, NearlyParallelEdges) {
  Solids c(spatial_scene(boxes_body({{Vec3::Zero(), Vec3::Ones()}}), {cube(0.5)}));
  for (double angle : {0.0, 1e-15, 1e-12, 1e-9}) {
    for (const Vec3& axis : {Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(1, 1, 1), Vec3(1, -2, 0.5)}) {
      const Quat q = axis_angle(angle, axis);
      for (double s : {+1.0, -1.0}) {
        const double g = 1.5 + s * kGap;
        const bool free = s > 0;
        const std::string what = "angle " + std::to_string(angle) + " side " + std::to_string(s);
        expect_all(c.all(), se3(Vec3(g, 0.5, 0.5), q), free, "face, " + what);
        expect_all(c.all(), se3(Vec3(g, g, 0.5), q), free, "edge, " + what);
        expect_all(c.all(), se3(Vec3(g, 0.5, g), q), free, "edge xz, " + what);
        expect_all(c.all(), se3(Vec3(g, g, g), q), free, "corner, " + what);
      }
    }
  }
}

TEST(SolidCheckers, PlanarRotatedSquare) {
  // World block [0,1]^2 x [0,1]; robot a square of half 0.5, z in [0, 1].
  Geometry square = boxes_body({{Vec3(-0.5, -0.5, 0), Vec3(0.5, 0.5, 1)}});
  Solids c(planar_scene(boxes_body({{Vec3(0, 0, 0), Vec3(1, 1, 1)}}), {square}));
  const double r = 0.5 * std::sqrt(2.0);  // half diagonal
  for (double s : {+1.0, -1.0}) {
    const bool free = s > 0;
    // Turned 45 degrees: a vertex leads along x (and along y).
    expect_all(c.all(), se2(1.0 + r + s * kGap, 0.5, kPi / 4), free, "vertex to face");
    expect_all(c.all(), se2(0.5, -r - s * kGap, kPi / 4), free, "vertex to face, -y");
    // Face to face, turned a full turn and a quarter turn.
    expect_all(c.all(), se2(1.5 + s * kGap, 0.5, 2 * kPi), free, "face to face, full turn");
    expect_all(c.all(), se2(0.5, 1.5 + s * kGap, kPi / 2), free, "face to face, quarter turn");
    // Turned 45 degrees next to the block's corner (1, 1): face of the
    // robot against the corner, along the diagonal.
    const double d = (0.5 + s * kGap) / std::sqrt(2.0);
    expect_all(c.all(), se2(1.0 + d, 1.0 + d, kPi / 4), free, "face to corner");
  }
  // Turned 45 degrees, its AABB overlaps the block's corner but it does not.
  expect_all(c.all(), se2(1.6, 1.6, kPi / 4), true, "AABB overlap only");
  expect_all(c.all(), se2(1.4, 1.4, 0.0), false, "unturned, overlapping");
}

// An L of two boxes: a bar [0,3]x[0,1] and a leg [0,1]x[0,3], z in [0,1].
Geometry planar_l() { return boxes_body({{Vec3(0, 0, 0), Vec3(3, 1, 1)}, {Vec3(0, 0, 0), Vec3(1, 3, 1)}}); }

TEST(SolidCheckers, PlanarLShapedRobotAroundABlock) {
  // A block in the L's concave corner: inside the robot's AABB, outside the robot.
  Solids c(planar_scene(boxes_body({{Vec3(1.5, 1.5, 0), Vec3(2.5, 2.5, 1)}}), {planar_l()}));
  expect_all(c.all(), se2(0, 0, 0), true, "block in the corner of the L");
  expect_all(c.all(), se2(0.5 - kGap, 0, 0), true, "leg just short of the block");
  expect_all(c.all(), se2(0.5 + kGap, 0, 0), false, "leg into the block");
  expect_all(c.all(), se2(0, 0.5 - kGap, 0), true, "bar just short of the block");
  expect_all(c.all(), se2(0, 0.5 + kGap, 0), false, "bar into the block");
  // Half a turn at (4, 4): the L wraps the block from the other side.
  expect_all(c.all(), se2(4, 4, kPi), true, "half turn around the block");
  expect_all(c.all(), se2(3.5 + kGap, 3.5 + kGap, kPi), true, "half turn, both arms just short");
  expect_all(c.all(), se2(3.5 - kGap, 4, kPi), false, "half turn, leg into the block");
  // A quarter turn: the bar runs along +y at x in [-1, 0] + x0.
  expect_all(c.all(), se2(1.5 - kGap, 0, kPi / 2), true, "quarter turn, bar left of the block");
  expect_all(c.all(), se2(1.5 + kGap, 0, kPi / 2), false, "quarter turn, bar touches the block");
  expect_all(c.all(), se2(2, 2, kPi / 2), false, "quarter turn, over the block");
}

TEST(SolidCheckers, LShapedRobotInANotch) {
  // A slot of width 1 + 2c between two blocks of height 2.
  const double c = 1e-3;
  Geometry world = boxes_body({{Vec3(-3, -3, 0), Vec3(-0.5 - c, 3, 2)}, {Vec3(0.5 + c, -3, 0), Vec3(3, 3, 2)}});
  // The robot: a leg that hangs into the slot and a bar that lies over the
  // right block, its frame at the top of the leg.
  Geometry l = boxes_body({{Vec3(-0.5, -0.5, -2), Vec3(0.5, 0.5, 0)}, {Vec3(-0.5, -0.5, 0), Vec3(3.5, 0.5, 1)}});
  Solids k(spatial_scene(world, {l}));
  const double z = 2 + c;
  expect_all(k.all(), se3(Vec3(0, 0, z)), true, "in the notch");
  expect_all(k.all(), se3(Vec3(0.9 * c, 0, z)), true, "shifted right, still clear");
  expect_all(k.all(), se3(Vec3(1.1 * c, 0, z)), false, "leg against the right wall");
  expect_all(k.all(), se3(Vec3(-1.1 * c, 0, z)), false, "leg against the left wall");
  expect_all(k.all(), se3(Vec3(0, 0, z - 0.9 * c)), true, "lowered, still clear");
  expect_all(k.all(), se3(Vec3(0, 0, z - 1.1 * c)), false, "bar on the right block");
  expect_all(k.all(), se3(Vec3(0, 0, z), axis_angle(1e-4, Vec3::UnitY())), true, "tilted a little");
  expect_all(k.all(), se3(Vec3(0, 0, z), axis_angle(1e-2, Vec3::UnitY())), false, "tilted, bar end dips");
  expect_all(k.all(), se3(Vec3(0, 0, z), axis_angle(kPi / 2, Vec3::UnitZ())), true, "bar turned along y");
  expect_all(k.all(), se3(Vec3(0, 0, z), axis_angle(kPi / 4, Vec3::UnitZ())), false, "leg turned 45 degrees");
  expect_all(k.all(), se3(Vec3(0, 0, z), axis_angle(kPi, Vec3::UnitZ())), true, "bar turned over the left block");
  expect_all(k.all(), se3(Vec3(0, 0, z), axis_angle(kPi, Vec3::UnitX())), false, "flipped: bar in the right block");
  expect_all(k.all(), se3(Vec3(-3, 0, z), axis_angle(kPi, Vec3::UnitZ())), false, "leg in the left block");
}

TEST(SolidCheckers, ConvexPrismForCcd) {
  // The triangle (0,0), (1,0), (0,1) extruded; a small cube's corner
  // approaches the hypotenuse x + y = 1 along the diagonal.
  Geometry prism;
  prism.add_convex_prism({{0, 0}, {1, 0}, {0, 1}}, 0.0, 1.0);
  Scene s = spatial_scene(prism, {cube(0.1)});
  CcdChecker gjk(s, CcdAlgorithm::kGjk), mpr(s, CcdAlgorithm::kMpr);
  for (double gap : {kGap, -kGap, 0.05, -0.05}) {
    const double centre = (1.2 + gap * std::sqrt(2.0)) / 2;  // corner at distance `gap` from the hypotenuse
    expect_all({&gjk, &mpr}, se3(Vec3(centre, centre, 0.5)), gap > 0, "corner to hypotenuse " + std::to_string(gap));
  }
  // Inside the triangle's AABB but beyond the hypotenuse.
  expect_all({&gjk, &mpr}, se3(Vec3(0.8, 0.8, 0.5)), true, "in the AABB, not in the prism");
}

TEST(SolidCheckers, ContainmentIsCollision) {
  // Robot wholly inside an obstacle, and an obstacle wholly inside the robot.
  Solids in(spatial_scene(boxes_body({{Vec3::Constant(-2), Vec3::Constant(2)}}), {cube(0.1)}));
  expect_all(in.all(), se3(Vec3::Zero()), false, "robot inside obstacle");
  expect_all(in.all(), se3(Vec3(1.5, -1.5, 1.5), axis_angle(0.7, Vec3(1, 2, 3))), false, "robot inside, rotated");
  Solids around(spatial_scene(boxes_body({{Vec3::Constant(-0.1), Vec3::Constant(0.1)}}), {cube(2.0)}));
  expect_all(around.all(), se3(Vec3::Zero()), false, "obstacle inside robot");
  expect_all(around.all(), se3(Vec3(1, 1, -1), axis_angle(0.3, Vec3(0, 1, 1))), false, "obstacle inside, rotated");
  // Two robots, one inside the other.
  Solids nested(spatial_scene(Geometry{}, {cube(1.0), cube(0.2)}));
  expect_all(nested.all(), join(se3(Vec3::Zero()), se3(Vec3(0.3, 0.2, 0.1), axis_angle(1.0, Vec3::UnitX()))), false,
             "robot inside robot");
}

TEST(SolidCheckers, RobotRobotContacts) {
  Scene s = spatial_scene(Geometry{}, {cube(0.5), cube(0.5)});
  Solids c(s);
  const double r = 0.5 * std::sqrt(2.0);
  for (double g : {kGap, -kGap}) {
    const bool free = g > 0;
    expect_all(c.all(), join(se3(Vec3::Zero()), se3(Vec3(1 + g, 0, 0))), free, "faces");
    expect_all(c.all(), join(se3(Vec3(1 + g, 1 + g, 1 + g)), se3(Vec3::Zero())), free, "corners");
    // Robot 1 turned 45 degrees about z: its edge meets robot 0's face.
    expect_all(c.all(), join(se3(Vec3::Zero()), se3(Vec3(0.5 + r + g, 0.2, 0), axis_angle(kPi / 4, Vec3::UnitZ()))),
               free, "edge to face");
    // Both turned the same way: faces again, along the turned x axis.
    const Quat q = axis_angle(0.8, Vec3(1, 2, 2));
    expect_all(c.all(), join(se3(Vec3(1, 2, 3), q), se3(Vec3(1, 2, 3) + q * Vec3(1 + g, 0.3, -0.2), q)), free,
               "both turned, faces");
  }
  // Without robot-robot checks, overlapping robots are valid.
  s.robot_robot = false;
  Solids off(s);
  expect_all(off.all(), join(se3(Vec3::Zero()), se3(Vec3(0.1, 0, 0))), true, "robot_robot off");

  // Three robots: only the last pair touches.
  Solids three(spatial_scene(Geometry{}, {cube(0.5), cube(0.5), cube(0.5)}));
  const State a = se3(Vec3(-5, 0, 0)), b = se3(Vec3(0, 0, 0));
  expect_all(three.all(), join(join(a, b), se3(Vec3(1 + kGap, 0, 0))), true, "three apart");
  expect_all(three.all(), join(join(a, b), se3(Vec3(1 - kGap, 0, 0))), false, "pair (1, 2) touches");

  // Planar pair, turned squares.
  Geometry square = boxes_body({{Vec3(-0.5, -0.5, 0), Vec3(0.5, 0.5, 1)}});
  Solids p(planar_scene(Geometry{}, {square, square}));
  for (double g : {kGap, -kGap}) {
    expect_all(p.all(), join(se2(0, 0, kPi / 4), se2(2 * r + g, 0, kPi / 4)), g > 0, "planar vertex to vertex");
    expect_all(p.all(), join(se2(0, 0, 0), se2(0.5 + r + g, 0, kPi / 4)), g > 0, "planar vertex to face");
  }
}

TEST(SolidCheckers, Bounds) {
  Scene s = spatial_scene(Geometry{}, {cube(0.1), cube(0.1)}, 1.0);  // bounds [-1, 1]^3
  Solids c(s);
  const State other = se3(Vec3(-0.5, -0.5, -0.5));
  const double in = std::nextafter(1.0, 0.0), out = std::nextafter(1.0, 2.0);
  expect_all(c.all(), join(se3(Vec3(1, 1, 1)), other), true, "on the boundary (closed)");
  expect_all(c.all(), join(se3(Vec3(in, -in, in)), other), true, "just inside");
  expect_all(c.all(), join(se3(Vec3(out, 0, 0)), other), false, "just outside in x");
  expect_all(c.all(), join(se3(Vec3(0, 0, -out)), other), false, "just outside in -z");
  expect_all(c.all(), join(other, se3(Vec3(0, out, 0))), false, "second robot outside");
  expect_all(c.all(), join(se3(Vec3(kNaN, 0, 0)), other), false, "NaN position");
  State nan_rotation = join(se3(Vec3(0.5, 0.5, 0.5)), other);
  nan_rotation[3] = kNaN;
  expect_all(c.all(), nan_rotation, false, "NaN quaternion");
  for (Checker* k : c.all()) {
    EXPECT_EQ(k->stats().out_of_bounds, 5u) << k->name();
    EXPECT_EQ(k->stats().invalid, 5u) << k->name();
    EXPECT_EQ(k->stats().narrow_phase, 0u) << k->name();
  }
  // Planar: z is not part of the state; the bounds' z range does not matter.
  Scene p = planar_scene(Geometry{}, {cube(0.1)}, 1.0);
  p.bounds = Eigen::AlignedBox3d(Vec3(-1, -1, 5), Vec3(1, 1, 6));
  Solids cp(p);
  expect_all(cp.all(), se2(1, -1, 3.0), true, "planar corner of the bounds");
  expect_all(cp.all(), se2(out, 0, 0), false, "planar outside");
  expect_all(cp.all(), se2(0, 0, kNaN), false, "planar NaN angle");
}

// ---------------------------------------------------------------- margin

TEST(SolidCheckers, MarginIsExactForCcd) {
  const double m = 0.1;
  CheckerOptions o;
  o.margin = m;
  Scene s = spatial_scene(boxes_body({{Vec3::Zero(), Vec3::Ones()}}), {cube(0.5)});
  Solids c(s, o);
  std::vector<Checker*> ccd = {&c.gjk, &c.mpr};
  const double eps = 1e-6;
  for (double s_ : {+1.0, -1.0}) {
    const bool free = s_ > 0;
    const double face = 1.5 + m + s_ * eps;
    expect_all(ccd, se3(Vec3(face, 0.5, 0.5)), free, "face at margin");
    const double edge = 1.5 + (m + s_ * eps) / std::sqrt(2.0);
    expect_all(ccd, se3(Vec3(edge, edge, 0.5)), free, "edge at margin (diagonal)");
    const double corner = 1.5 + (m + s_ * eps) / std::sqrt(3.0);
    expect_all(ccd, se3(Vec3(corner, corner, corner)), free, "corner at margin (diagonal)");
    // The box checker grows the half extents by m: exact across faces.
    expect_all({&c.box}, se3(Vec3(face, 0.5, 0.5)), free, "box, face at margin");
  }
  // Rotated robot: its vertex leads; exact for ccd.
  const Quat q = axis_angle(0.9, Vec3(1, 2, 3));
  const double e = x_extent(q, Vec3::Constant(0.5));
  Solids wall(spatial_scene(boxes_body({{Vec3(0, -5, -5), Vec3(1, 5, 5)}}), {cube(0.5)}), o);
  expect_all({&wall.gjk, &wall.mpr}, se3(Vec3(1 + e + m + eps, 0, 0), q), true, "rotated, beyond margin");
  expect_all({&wall.gjk, &wall.mpr, &wall.box}, se3(Vec3(1 + e + m - eps, 0, 0), q), false, "rotated, within margin");
}

TEST(SolidCheckers, MarginIsConservativeForBox) {
  const double m = 0.1;
  CheckerOptions o;
  o.margin = m;
  Solids c(spatial_scene(boxes_body({{Vec3::Zero(), Vec3::Ones()}}), {cube(0.5)}), o);
  // Corner gap g on each axis: distance g sqrt(3) > m, yet g < m.
  const double g = 1.2 * m / std::sqrt(3.0);
  const State diagonal = se3(Vec3(1.5 + g, 1.5 + g, 1.5 + g));
  EXPECT_TRUE(c.gjk.valid(diagonal.data()));
  EXPECT_TRUE(c.mpr.valid(diagonal.data()));
  EXPECT_FALSE(c.box.valid(diagonal.data())) << "box margin is a superset of the exact inflation";
  // Beyond m on one axis: free for all.
  expect_all(c.all(), se3(Vec3(1.5 + m + 1e-6, 1.5 + g, 1.5 + g)), true, "beyond margin on x");
}

TEST(SolidCheckers, RobotRobotMarginCountsTwice) {
  const double m = 0.05, eps = 1e-6;
  CheckerOptions o;
  o.margin = m;
  Solids c(spatial_scene(Geometry{}, {cube(0.5), cube(0.5)}), o);
  expect_all(c.all(), join(se3(Vec3::Zero()), se3(Vec3(1 + 2 * m + eps, 0, 0))), true, "beyond 2 margin");
  expect_all(c.all(), join(se3(Vec3::Zero()), se3(Vec3(1 + 2 * m - eps, 0, 0))), false, "within 2 margin");
  expect_all(c.all(), join(se3(Vec3::Zero()), se3(Vec3(1 + 1.5 * m, 0, 0))), false, "within 2 margin, beyond 1");
  const double d = 1 + (2 * m + eps) / std::sqrt(3.0);
  expect_all({&c.gjk, &c.mpr}, join(se3(Vec3::Zero()), se3(Vec3(d, d, d))), true, "corners beyond 2 margin (exact)");
  const double d2 = 1 + (2 * m - eps) / std::sqrt(3.0);
  expect_all(c.all(), join(se3(Vec3::Zero()), se3(Vec3(d2, d2, d2))), false, "corners within 2 margin");
}

// ---------------------------------------------------------------- counters

TEST(SolidCheckers, StatsCounters) {
  Scene s = spatial_scene(boxes_body({{Vec3::Zero(), Vec3::Ones()}}), {cube(0.5)}, 5.0);
  Solids c(s);
  for (Checker* k : c.all()) {
    const std::string n = k->name();
    k->valid(se3(Vec3(9, 0, 0)).data());  // out of bounds
    EXPECT_EQ(k->stats().calls, 1u) << n;
    EXPECT_EQ(k->stats().out_of_bounds, 1u) << n;
    EXPECT_EQ(k->stats().invalid, 1u) << n;
    EXPECT_EQ(k->stats().narrow_phase, 0u) << n;
    EXPECT_TRUE(k->valid(se3(Vec3(4, 4, 4)).data()));  // far: the broad phase alone clears it
    EXPECT_EQ(k->stats().calls, 2u) << n;
    EXPECT_EQ(k->stats().narrow_phase, 0u) << n;
    EXPECT_EQ(k->stats().certified_free, 1u) << n;
    // Turned 45 degrees by the cube's vertical edge: boxes overlap, solids do not.
    EXPECT_TRUE(k->valid(se3(Vec3(1.6, 1.6, 0.5), axis_angle(kPi / 4, Vec3::UnitZ())).data())) << n;
    EXPECT_EQ(k->stats().narrow_phase, 1u) << n;
    EXPECT_EQ(k->stats().certified_free, 1u) << n;
    EXPECT_EQ(k->stats().invalid, 1u) << n;
    EXPECT_FALSE(k->valid(se3(Vec3(0.5, 0.5, 0.5)).data())) << n;
    EXPECT_EQ(k->stats().calls, 4u) << n;
    EXPECT_EQ(k->stats().invalid, 2u) << n;
    EXPECT_EQ(k->stats().out_of_bounds, 1u) << n;
    EXPECT_EQ(k->stats().narrow_phase, 2u) << n;
    k->reset_stats();
    EXPECT_EQ(k->stats().calls, 0u);
    EXPECT_EQ(k->stats().invalid, 0u);
    EXPECT_EQ(k->stats().out_of_bounds, 0u);
    EXPECT_EQ(k->stats().narrow_phase, 0u);
    EXPECT_EQ(k->stats().certified_free, 0u);
  }
  // Robot pairs: one narrow test for two overlapping robots in an empty world.
  Solids pair(spatial_scene(Geometry{}, {cube(0.5), cube(0.5)}));
  for (Checker* k : pair.all()) {
    EXPECT_FALSE(k->valid(join(se3(Vec3::Zero()), se3(Vec3(0.5, 0, 0))).data()));
    EXPECT_EQ(k->stats().narrow_phase, 1u) << k->name();
    EXPECT_EQ(k->stats().certified_free, 2u) << k->name();  // both clear of the (empty) world
    EXPECT_TRUE(k->valid(join(se3(Vec3::Zero()), se3(Vec3(3, 0, 0))).data()));
    EXPECT_EQ(k->stats().narrow_phase, 1u) << k->name() << ": robots apart need no narrow phase";
  }
}

// ---------------------------------------------------------------- broad phase

// A lattice of 20^3 = 8000 boxes; a small robot meets at most the 8 around it.
TEST(SolidCheckers, BroadPhaseRunsFewNarrowTests) {
  Geometry world;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      for (int k = 0; k < 20; ++k)
        world.add_box(Vec3(i, j, k) - Vec3::Constant(0.3), Vec3(i, j, k) + Vec3::Constant(0.3));
  Scene s = spatial_scene(world, {cube(0.15)}, 20.0);
  Solids c(s);
  Rng rng(5);
  int collisions = 0;
  for (int n = 0; n < 1000; ++n) {
    const State st = se3(Vec3(rng.uniform(0, 19), rng.uniform(0, 19), rng.uniform(0, 19)), random_rotation(rng));
    for (Checker* k : c.all()) {
      const auto before = k->stats().narrow_phase;
      collisions += !k->valid(st.data());
      EXPECT_LE(k->stats().narrow_phase - before, 8u) << k->name();
    }
  }
  EXPECT_GT(collisions, 300);
  // Lattice holes: the robot's AABB meets no box at all.
  for (Checker* k : c.all()) {
    k->reset_stats();
    EXPECT_TRUE(k->valid(se3(Vec3(5.5, 6.5, 7.5), axis_angle(0.1, Vec3::UnitZ())).data()));
    EXPECT_EQ(k->stats().narrow_phase, 0u);
    EXPECT_EQ(k->stats().certified_free, 1u);
  }
}

// Random boxes in [0, 10]^3, with half extents in [0.2, 1.2].
struct RandomBoxes {
  std::vector<std::pair<Vec3, Vec3>> boxes;  // centre, half
};

RandomBoxes random_boxes(Rng& rng, int count, bool planar) {
  RandomBoxes out;
  for (int i = 0; i < count; ++i) {
    Vec3 c(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 10));
    Vec3 h(rng.uniform(0.2, 1.2), rng.uniform(0.2, 1.2), rng.uniform(0.2, 1.2));
    if (planar) c.z() = 0.5, h.z() = 0.5;
    out.boxes.emplace_back(c, h);
  }
  return out;
}

// The boxes, each grown by `grow` (negative: shrunk) on every side.
Geometry body_of(const RandomBoxes& b, double grow) {
  Geometry g;
  for (const auto& [c, h] : b.boxes) g.add_box(c - h - Vec3::Constant(grow), c + h + Vec3::Constant(grow));
  return g;
}

// An L of two boxes about the robot's origin (random proportions).
RandomBoxes random_l(Rng& rng, bool planar) {
  RandomBoxes l;
  const double t = rng.uniform(0.1, 0.3), a = rng.uniform(0.5, 1.0), b = rng.uniform(0.5, 1.0);
  const double hz = planar ? 0.5 : t;
  const double cz = planar ? 0.5 : 0.0;
  l.boxes.emplace_back(Vec3(a / 2, 0, cz), Vec3(a / 2 + t, t, hz));
  l.boxes.emplace_back(Vec3(0, b / 2, cz), Vec3(t, b / 2 + t, hz));
  return l;
}

struct RandomScene {
  RandomBoxes world;
  std::vector<RandomBoxes> robots;
  bool planar = false;

  Scene build(double grow) const {
    std::vector<Geometry> rs;
    for (const auto& r : robots) rs.push_back(body_of(r, grow));
    Scene s = planar ? planar_scene(body_of(world, grow), rs, 10.0) : spatial_scene(body_of(world, grow), rs, 10.0);
    s.bounds = Eigen::AlignedBox3d(Vec3::Zero(), Vec3::Constant(10));
    return s;
  }

  State random_state(Rng& rng) const {
    State st;
    for (std::size_t r = 0; r < robots.size(); ++r) {
      if (planar)
        st = join(st, se2(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(-kPi, kPi)));
      else
        st = join(st, se3(Vec3(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 10)), random_rotation(rng)));
    }
    return st;
  }
};

// About half the poses collide: fewer obstacles in the plane, where each
// blocks a larger share of the free space.
int obstacles_for(bool planar) { return planar ? 8 : 40; }

RandomScene random_scene(Rng& rng, int obstacles, int robots, bool planar) {
  RandomScene s;
  s.planar = planar;
  s.world = random_boxes(rng, obstacles, planar);
  for (int i = 0; i < robots; ++i) s.robots.push_back(random_l(rng, planar));
  return s;
}

// The tree may only skip boxes that cannot touch: one checker per obstacle,
// OR-ed, must give the same answer as the whole world.
TEST(SolidCheckers, TreeMatchesOneObstacleAtATime) {
  Rng rng(21);
  for (bool planar : {false, true}) {
    RandomScene rs = random_scene(rng, planar ? 25 : 150, 1, planar);
    Scene whole = rs.build(0.0);
    BoxChecker box(whole);
    CcdChecker gjk(whole, CcdAlgorithm::kGjk);
    std::vector<std::unique_ptr<BoxChecker>> single_box;
    std::vector<std::unique_ptr<CcdChecker>> single_gjk;
    for (const Box& b : whole.obstacles.boxes) {
      Scene one = whole;
      one.obstacles = boxes_body({{b.lower, b.upper}});
      single_box.push_back(std::make_unique<BoxChecker>(one));
      single_gjk.push_back(std::make_unique<CcdChecker>(one, CcdAlgorithm::kGjk));
    }
    int invalid = 0;
    for (int n = 0; n < 400; ++n) {
      const State st = rs.random_state(rng);
      bool box_free = true, gjk_free = true;
      for (auto& c : single_box) box_free = c->valid(st.data()) && box_free;
      for (auto& c : single_gjk) gjk_free = c->valid(st.data()) && gjk_free;
      EXPECT_EQ(box.valid(st.data()), box_free) << "pose " << n;
      EXPECT_EQ(gjk.valid(st.data()), gjk_free) << "pose " << n;
      invalid += !box_free;
    }
    EXPECT_GT(invalid, 40);
    EXPECT_LT(invalid, 360);
  }
}

// ---------------------------------------------------------------- cross-check

struct CrossCheckResult {
  int poses = 0, invalid = 0, disagreements = 0, near_contact = 0;
  int random_poses = 0, random_disagreements = 0;  // of the uniformly drawn poses only
  int gjk_differs = 0, mpr_differs = 0;            // from the box checker
  int gjk_free_box_not = 0;                        // ... of which GJK said free (the unsafe side)
};

// Box vs GJK vs MPR on random poses of a random scene (plus poses brought
// to within 1e-9 of contact by bisection). Disagreements are allowed only
// near contact: where the exact box checker answers differently on the
// scene shrunk and grown by `tolerance`.
CrossCheckResult cross_check(std::uint64_t seed, bool planar, int robots, int poses, double tolerance) {
  Rng rng(seed);
  RandomScene rs = random_scene(rng, obstacles_for(planar), robots, planar);
  Scene scene = rs.build(0.0);
  Solids c(scene);
  BoxChecker grown(rs.build(tolerance)), shrunk(rs.build(-tolerance));
  CrossCheckResult out;
  const auto compare = [&](const State& st, bool random) {
    ++out.poses;
    out.random_poses += random;
    const bool b = c.box.valid(st.data()), g = c.gjk.valid(st.data()), m = c.mpr.valid(st.data());
    out.invalid += !b;
    if (b == g && g == m) return;
    ++out.disagreements;
    out.random_disagreements += random;
    out.gjk_differs += g != b;
    out.gjk_free_box_not += g && !b;
    out.mpr_differs += m != b;
    const bool near = grown.valid(st.data()) != shrunk.valid(st.data());
    out.near_contact += near;
    EXPECT_TRUE(near) << "box " << b << " gjk " << g << " mpr " << m << " far from contact, seed " << seed;
  };
  for (int n = 0; n < poses; ++n) {
    const State a = rs.random_state(rng);
    compare(a, true);
    // Every fourth pose: bisect towards another pose of the other answer,
    // so that a good share of the poses sit right at contact.
    if (n % 4 != 0) continue;
    State b = rs.random_state(rng);
    const bool va = c.box.valid(a.data());
    if (c.box.valid(b.data()) == va) continue;
    // Positions are interpolated, rotations kept from `a` (the boundary in t is still a contact).
    double lo = 0.0, hi = 1.0;
    State mid = a;
    const int pose_size = planar ? 3 : 7, axes = planar ? 2 : 3;
    const auto at = [&](double t) {
      for (int r = 0; r < robots; ++r)
        for (int i = 0; i < axes; ++i)
          mid[r * pose_size + i] = (1 - t) * a[r * pose_size + i] + t * b[r * pose_size + i];
      return mid;
    };
    for (int it = 0; it < 40; ++it) {
      const double t = 0.5 * (lo + hi);
      if (c.box.valid(at(t).data()) == va)
        lo = t;
      else
        hi = t;
    }
    compare(at(lo), false);
    compare(at(hi), false);
    // A little way off the contact (about 1e-5 along the segment): still
    // close, but mostly beyond the tolerance, so all three must agree there.
    compare(at(std::max(0.0, lo - 1e-6)), false);
    compare(at(std::min(1.0, hi + 1e-6)), false);
  }
  std::printf(
      "cross-check seed %llu %s robots %d: %d poses (%d random), %d invalid, %d disagreements (%d near contact, "
      "%d among random poses; gjk differs from box %d (%d free), mpr %d)\n",
      static_cast<unsigned long long>(seed), planar ? "planar" : "spatial", robots, out.poses, out.random_poses,
      out.invalid, out.disagreements, out.near_contact, out.random_disagreements, out.gjk_differs, out.gjk_free_box_not,
      out.mpr_differs);
  return out;
}

TEST(SolidCheckers, CrossCheckSpatial) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const CrossCheckResult r = cross_check(seed, false, 2, 1500, 1e-6);
    EXPECT_GT(r.poses, 1500);
    EXPECT_GT(r.invalid, r.poses / 10);
    EXPECT_LT(r.invalid, r.poses * 9 / 10);
    EXPECT_EQ(r.disagreements, r.near_contact);
    EXPECT_LE(r.random_disagreements, r.random_poses / 200);  // contact is rare in uniform poses
  }
}

TEST(SolidCheckers, CrossCheckPlanar) {
  for (std::uint64_t seed : {4, 5}) {
    const CrossCheckResult r = cross_check(seed, true, 3, 1500, 1e-6);
    EXPECT_GT(r.invalid, r.poses / 10);
    EXPECT_LT(r.invalid, r.poses * 9 / 10);
    EXPECT_EQ(r.disagreements, r.near_contact);
    EXPECT_LE(r.random_disagreements, r.random_poses / 200);  // contact is rare in uniform poses
  }
}

// With a margin: the box checker's inflation contains the exact one, and
// GJK and MPR agree with each other.
TEST(SolidCheckers, CrossCheckWithMargin) {
  Rng rng(8);
  RandomScene rs = random_scene(rng, 60, 2, false);
  const double m = 0.05, tol = 1e-6;
  CheckerOptions o, lo_o, hi_o;
  o.margin = m;
  lo_o.margin = m - tol;
  hi_o.margin = m + tol;
  Scene scene = rs.build(0.0);
  Solids c(scene, o);
  CcdChecker gjk_lo(scene, CcdAlgorithm::kGjk, lo_o), gjk_hi(scene, CcdAlgorithm::kGjk, hi_o);
  CcdChecker gjk_plain(scene, CcdAlgorithm::kGjk);
  int box_only = 0, inflated_only = 0;
  for (int n = 0; n < 3000; ++n) {
    const State st = rs.random_state(rng);
    const bool b = c.box.valid(st.data()), g = c.gjk.valid(st.data()), mp = c.mpr.valid(st.data());
    const bool near = gjk_lo.valid(st.data()) != gjk_hi.valid(st.data());
    if (!g || !mp) {
      EXPECT_TRUE(!b || near) << "box margin must be a superset, pose " << n;
    }
    if (g != mp) {
      EXPECT_TRUE(near) << "gjk and mpr disagree far from the margin, pose " << n;
    }
    box_only += (!b && g);
    inflated_only += (!g && gjk_plain.valid(st.data()));
  }
  EXPECT_GT(inflated_only, 10) << "the margin changes some answers";
  EXPECT_GT(box_only, 0) << "the box margin is (a little) conservative";
}

// ---------------------------------------------------------------- allocation

TEST(SolidCheckers, ValidDoesNotAllocate) {
  {
    // The counter sees allocations (so this test can fail).
    static void* volatile sink;
    const auto before = test::allocation_count();
    sink = ::operator new(64);
    ::operator delete(sink);
    ASSERT_EQ(test::allocation_count(), before + 1);
  }
  Rng rng(31);
  for (bool planar : {false, true}) {
    RandomScene rs = random_scene(rng, obstacles_for(planar), 3, planar);
    CheckerOptions o;
    o.margin = 0.01;
    Scene scene = rs.build(0.0);
    BoxChecker box(scene, o);
    CcdChecker gjk(scene, CcdAlgorithm::kGjk, o), mpr(scene, CcdAlgorithm::kMpr, o);
    std::vector<State> states;
    for (int n = 0; n < 2000; ++n) states.push_back(rs.random_state(rng));
    states.push_back(State(states[0].size(), kNaN));
    for (Checker* k : std::vector<Checker*>{&box, &gjk, &mpr}) {
      for (const State& st : states) k->valid(st.data());  // warm-up
      const auto before = test::allocation_count();
      int free = 0;
      for (int rep = 0; rep < 3; ++rep)
        for (const State& st : states) free += k->valid(st.data());
      EXPECT_EQ(test::allocation_count(), before) << k->name() << (planar ? " planar" : " spatial");
      EXPECT_GT(free, 0);
      EXPECT_LT(free, 3 * static_cast<int>(states.size()));
    }
  }
  HypercubeWorld world{.dimension = 12, .lower = 0.25, .upper = 0.75};
  HypercubeChecker hc(world);
  std::vector<double> points(12 * 1000);
  for (double& x : points) x = rng.uniform(-0.1, 1.1);
  const auto before = test::allocation_count();
  int free = 0;
  for (int i = 0; i < 1000; ++i) free += hc.valid(points.data() + 12 * i);
  EXPECT_EQ(test::allocation_count(), before);
  EXPECT_GE(free, 0);
}

// ---------------------------------------------------------------- hypercube

TEST(HypercubeChecker, EveryDimensionBoundaryCases) {
  for (int d = 1; d <= 16; ++d) {
    HypercubeChecker c(HypercubeWorld{.dimension = d, .lower = 0.25, .upper = 0.75});
    SCOPED_TRACE("d = " + std::to_string(d));
    EXPECT_EQ(c.state_size(), d);
    EXPECT_EQ(c.name(), "hypercube");
    const auto valid = [&](std::vector<double> x) { return c.valid(x.data()); };
    std::vector<double> x(d, 0.5);
    EXPECT_FALSE(valid(x)) << "centre";
    EXPECT_TRUE(valid(std::vector<double>(d, 0.0))) << "start corner";
    EXPECT_TRUE(valid(std::vector<double>(d, 1.0))) << "goal corner (cube is closed)";
    EXPECT_FALSE(valid(std::vector<double>(d, 0.25))) << "obstacle's lower corner";
    EXPECT_FALSE(valid(std::vector<double>(d, 0.75))) << "obstacle's upper corner";
    EXPECT_TRUE(valid(std::vector<double>(d, std::nextafter(0.25, 0.0)))) << "just below the lower corner";
    for (int i = 0; i < d; ++i) {
      x.assign(d, 0.5);
      x[i] = 0.75;
      EXPECT_FALSE(valid(x)) << "on the upper face " << i;
      x[i] = std::nextafter(0.75, 1.0);
      EXPECT_TRUE(valid(x)) << "just past the upper face " << i;
      x[i] = 0.25;
      EXPECT_FALSE(valid(x)) << "on the lower face " << i;
      x[i] = std::nextafter(0.25, 0.0);
      EXPECT_TRUE(valid(x)) << "just past the lower face " << i;
      x[i] = 1.0;
      EXPECT_TRUE(valid(x)) << "on the unit cube's face " << i;
      x[i] = std::nextafter(1.0, 2.0);
      EXPECT_FALSE(valid(x)) << "just outside the unit cube " << i;
      x[i] = -0.0;
      EXPECT_TRUE(valid(x));
      x[i] = -1e-300;
      EXPECT_FALSE(valid(x)) << "just below 0 on " << i;
      x[i] = kNaN;
      EXPECT_FALSE(valid(x)) << "NaN on " << i;
    }
    // Out of bounds counts, every call counted.
    EXPECT_EQ(c.stats().calls, 6u + 9u * d);
    EXPECT_EQ(c.stats().out_of_bounds, 3u * d);
    EXPECT_EQ(c.stats().invalid, 3u + 5u * d);
    EXPECT_EQ(c.stats().narrow_phase, 6u + 6u * d);
  }
}

TEST(HypercubeChecker, MarginIsExact) {
  // Dyadic values, so distances and their squares are exact.
  const double m = 0.125;
  CheckerOptions o;
  o.margin = m;
  for (int d : {1, 2, 3, 8, 16}) {
    HypercubeChecker c(HypercubeWorld{.dimension = d, .lower = 0.25, .upper = 0.75}, o);
    std::vector<double> x(d, 0.5);
    x[0] = 0.75 + m;
    EXPECT_FALSE(c.valid(x.data())) << "distance exactly m, d = " << d;
    // One step beyond: the smallest that survives the rounding of
    // x - upper (an ulp of x; below the obstacle an ulp of x is smaller than
    // an ulp of the distance, so step by 1e-15 there).
    x[0] = std::nextafter(0.75 + m, 1.0);
    EXPECT_TRUE(c.valid(x.data())) << "just beyond m, d = " << d;
    x[0] = 0.25 - m;
    EXPECT_FALSE(c.valid(x.data()));
    x[0] = 0.25 - m - 1e-15;
    EXPECT_TRUE(c.valid(x.data()));
    if (d >= 2) {
      // Diagonal: distance e sqrt(2) against m.
      const double e = m / std::sqrt(2.0);
      x.assign(d, 0.5);
      x[0] = x[1] = 0.75 + e * (1 + 1e-9);
      EXPECT_TRUE(c.valid(x.data())) << "diagonal beyond m";
      x[0] = x[1] = 0.75 + e * (1 - 1e-9);
      EXPECT_FALSE(c.valid(x.data())) << "diagonal within m";
      // 3-4-5 in dyadic numbers: distance exactly 5/32 against a margin of 5/32.
      CheckerOptions o5;
      o5.margin = 5.0 / 32;
      HypercubeChecker c5(HypercubeWorld{.dimension = d, .lower = 0.25, .upper = 0.75}, o5);
      x.assign(d, 0.5);
      x[0] = 0.75 + 3.0 / 32;
      x[1] = 0.25 - 4.0 / 32;
      EXPECT_FALSE(c5.valid(x.data())) << "3-4-5 at distance exactly m";
      x[1] -= 1e-15;
      EXPECT_TRUE(c5.valid(x.data())) << "3-4-5 just beyond m";
    }
  }
  // Corner of the obstacle, every axis beyond by e: distance e sqrt(d).
  for (int d = 1; d <= 16; ++d) {
    HypercubeChecker c(HypercubeWorld{.dimension = d, .lower = 0.25, .upper = 0.75}, o);
    const double e = m / std::sqrt(static_cast<double>(d));
    std::vector<double> x(d, 0.75 + e * (1 + 1e-9));
    EXPECT_TRUE(c.valid(x.data())) << d;
    x.assign(d, 0.75 + e * (1 - 1e-9));
    EXPECT_FALSE(c.valid(x.data())) << d;
  }
}

TEST(HypercubeChecker, MatchesReferenceOnRandomPoints) {
  Rng rng(77);
  for (int d = 1; d <= 16; ++d) {
    for (double margin : {0.0, 0.03, 0.2}) {
      const double mu = rng.uniform(0.05, 0.9);
      const double side = std::pow(mu, 1.0 / d);
      HypercubeWorld w{.dimension = d, .lower = 0.5 - side / 2, .upper = 0.5 + side / 2};
      CheckerOptions o;
      o.margin = margin;
      HypercubeChecker c(w, o);
      int invalid = 0;
      for (int n = 0; n < 500; ++n) {
        std::vector<double> x(d);
        for (double& v : x) v = rng.uniform(-0.05, 1.05);
        bool inside = true;
        double dist2 = 0.0;
        for (double v : x) {
          inside = inside && v >= 0.0 && v <= 1.0;
          const double q = std::clamp(v, w.lower, w.upper);
          dist2 += (v - q) * (v - q);
        }
        const double dist = std::sqrt(dist2);
        if (inside && std::abs(dist - margin) < 1e-12) continue;  // too close to call
        const bool expected = inside && (margin == 0.0 ? dist2 > 0.0 : dist > margin);
        EXPECT_EQ(c.valid(x.data()), expected) << "d " << d << " margin " << margin;
        invalid += !expected;
      }
      EXPECT_GT(invalid, 0);
    }
  }
}

TEST(HypercubeChecker, RejectsBadWorlds) {
  EXPECT_THROW(HypercubeChecker(HypercubeWorld{.dimension = 0}), InputError);
  EXPECT_THROW(HypercubeChecker(HypercubeWorld{.dimension = 3, .lower = 0.8, .upper = 0.2}), InputError);
  EXPECT_THROW(HypercubeChecker(HypercubeWorld{.dimension = 3, .lower = kNaN, .upper = 0.2}), InputError);
  // A degenerate obstacle (a point) is allowed: only the point collides.
  HypercubeChecker point(HypercubeWorld{.dimension = 2, .lower = 0.5, .upper = 0.5});
  const double at[2] = {0.5, 0.5}, off[2] = {0.5, std::nextafter(0.5, 1.0)};
  EXPECT_FALSE(point.valid(at));
  EXPECT_TRUE(point.valid(off));
  // Through the base class.
  Checker& base = point;
  EXPECT_FALSE(base.valid(at));
  EXPECT_EQ(base.stats().calls, 3u);
}

}  // namespace
}  // namespace nncd
