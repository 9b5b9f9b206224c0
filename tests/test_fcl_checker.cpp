// nncd's FCL checker: the clearance field never over-estimates, the sphere
// trees cover their bodies, and valid() answers exactly what FCL called the
// OMPL.app way answers, on every pose, for every bounding volume, with and
// without the clearance test; margins, errors, counters, no allocation.

#include <gtest/gtest.h>

#include <algorithm>

#include "alloc_counter.hpp"
#include "nncd/collision/checker_registry.hpp"
#include "nncd/collision/clearance_field.hpp"
#include "nncd/collision/fcl_checker.hpp"
#include "nncd/collision/sphere_tree.hpp"
#include "nncd/core/error.hpp"
#include "nncd/scenario/omplapp_problem.hpp"
#include "peers/omplapp_fcl.hpp"
#include "scene_fixtures.hpp"

namespace nncd {
namespace {

double brute_distance(const TriangleMesh& mesh, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles)
    best = std::min(best, point_triangle_distance(p, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]));
  return best;
}

TEST(PointTriangleDistance, MatchesDenseSamplingOfTheTriangle) {
  Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    Vec3 v[3];
    for (auto& x : v) x = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (trial % 10 == 0) v[2] = v[0] + 0.5 * (v[1] - v[0]);  // degenerate: a segment
    const Vec3 p(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    const double d = point_triangle_distance(p, v[0], v[1], v[2]);
    double sampled = std::numeric_limits<double>::infinity();
    const int n = 300;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double a = double(i) / n, b = double(j) / n;
        sampled = std::min(sampled, (p - (v[0] + a * (v[1] - v[0]) + b * (v[2] - v[0]))).norm());
      }
    EXPECT_LE(d, sampled + 1e-12) << trial;
    EXPECT_GE(d, sampled - 0.02) << trial;  // the sampling is 1/300 fine over sides <= 3.5
  }
  EXPECT_DOUBLE_EQ(point_triangle_distance(Vec3(0.2, 0.2, 3), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)), 3.0);
  EXPECT_DOUBLE_EQ(point_triangle_distance(Vec3(-3, -4, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)), 5.0);
}

TEST(ClearanceField, NeverExceedsTheDistanceAndIsTightWithinTheCap) {
  const Scene scene = test::spatial_scene(1, 12, 5);
  const TriangleMesh& world = scene.obstacles.mesh;
  const Eigen::AlignedBox3d region(Vec3::Constant(-1), Vec3::Constant(11));
  const ClearanceField field(world, region, 40, 1.5);
  Rng rng(8);
  int tight = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p(rng.uniform(-2, 12), rng.uniform(-2, 12), rng.uniform(-2, 12));
    const double truth = brute_distance(world, p);
    const double bound = field.lower_bound(p);
    ASSERT_LE(bound, truth) << p.transpose();
    // Inside the grid and below the cap the bound loses at most twice the
    // distance to the nearest vertex (half a diagonal each way), plus twice
    // the seeds' half diagonal where the vertex is beyond the exact band
    // (clearance_field.hpp).
    if (region.contains(p) && truth < 1.5 - 2 * field.spacing()) {
      EXPECT_GE(bound, truth - 2.0 * std::sqrt(3.0) * field.spacing() - 1e-6);
      ++tight;
    }
  }
  EXPECT_GT(tight, 300);
  EXPECT_EQ(ClearanceField().lower_bound(Vec3::Zero()), 0.0);
  EXPECT_GT(ClearanceField(TriangleMesh{}, region, 10, 1.0).lower_bound(Vec3::Zero()), 1e100);
}

// side() answers only what is true: inside a closed part (a box here) or
// outside all of them; it answers for most points away from the surfaces.
TEST(ClearanceField, SideIsSureWhenItAnswers) {
  Rng rng(9);
  Geometry world;
  std::vector<Eigen::AlignedBox3d> boxes;
  for (int i = 0; i < 15; ++i) {
    const Vec3 c(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 10));
    const Vec3 half(rng.uniform(0.3, 2), rng.uniform(0.3, 2), rng.uniform(0.3, 2));
    world.add_box(c - half, c + half);  // some overlap: the union is what counts
    boxes.emplace_back(c - half, c + half);
  }
  TriangleMesh open_sheet;  // not closed: distance only, no inside
  open_sheet.vertices = {Vec3(0, 0, 5), Vec3(10, 0, 5), Vec3(0, 10, 5)};
  open_sheet.triangles = {{0, 1, 2}};
  world.add_mesh(open_sheet);
  const ClearanceField field(world.mesh, Eigen::AlignedBox3d(Vec3::Constant(-1), Vec3::Constant(11)), 40, 2.0);
  ASSERT_TRUE(field.has_solids());
  int answered = 0, inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p(rng.uniform(-1, 11), rng.uniform(-1, 11), rng.uniform(-1, 11));
    bool truth = false;
    for (const auto& b : boxes) truth = truth || b.contains(p);
    const ClearanceField::Side side = field.side(p);
    if (side == ClearanceField::Side::kUnknown) continue;
    ++answered;
    inside += side == ClearanceField::Side::kInside;
    ASSERT_EQ(side == ClearanceField::Side::kInside, truth) << p.transpose();
  }
  EXPECT_GT(answered, 15000);
  EXPECT_GT(inside, 1000);
  EXPECT_FALSE(ClearanceField(open_sheet, Eigen::AlignedBox3d(Vec3::Zero(), Vec3::Constant(10)), 10, 1.0).has_solids());
}

// Whether some root-to-leaf path below `at` has spheres that all hold p.
bool covered(const SphereTree& tree, std::uint32_t at, const Vec3& p) {
  const SphereNode& n = tree.node(at);
  if ((p - n.centre).norm() > n.radius) return false;
  if (n.child_count == 0) return true;
  for (std::uint32_t c = 0; c < n.child_count; ++c)
    if (covered(tree, n.first_child + c, p)) return true;
  return false;
}

// Every point of every triangle is in the root sphere and in the spheres of
// a whole path down to a leaf (what clearing a body by its leaves needs).
TEST(SphereTree, CoversEverySurfacePoint) {
  Rng rng(4);
  for (const TriangleMesh& body : {test::blob_mesh(rng, 1.0), box_mesh(Vec3(-1, -0.5, 0), Vec3(1, 0.5, 0)),
                                   test::spatial_scene(2, 0, 1).robots[1].mesh}) {
    const SphereTree tree(body, 4);
    ASSERT_FALSE(tree.empty());
    EXPECT_GT(tree.size(), 8u);
    // A node that says it holds a surface point does.
    int touching = 0;
    for (std::uint32_t i = 0; i < tree.size(); ++i) {
      const SphereNode& n = tree.node(i);
      if (!n.touches_surface) continue;
      ++touching;
      EXPECT_LE(brute_distance(body, n.centre), n.radius) << i;
    }
    EXPECT_GT(touching, static_cast<int>(tree.size()) / 4);
    for (const auto& t : body.triangles)
      for (int s = 0; s < 40; ++s) {
        double a = rng.uniform01(), b = rng.uniform01();
        if (a + b > 1) a = 1 - a, b = 1 - b;
        const Vec3 p = body.vertices[t[0]] + a * (body.vertices[t[1]] - body.vertices[t[0]]) +
                       b * (body.vertices[t[2]] - body.vertices[t[0]]);
        ASSERT_LE((p - tree.root().centre).norm(), tree.root().radius);
        ASSERT_TRUE(covered(tree, 0, p)) << "point " << p.transpose() << " has no leaf sphere holding it";
      }
  }
}

struct SceneCase {
  const char* name;
  Scene scene;
};

std::vector<SceneCase> scene_cases() {
  return {{"spatial_1_robot", test::spatial_scene(1, 30, 11)},
          {"spatial_3_robots", test::spatial_scene(3, 20, 12)},
          {"planar_4_robots", test::planar_scene(4, 25, 13)},
          {"planar_empty_world", test::planar_scene(3, 0, 14)}};
}

// FCL as OMPL.app calls it is a registered checker too (the paper's stack
// runs on it): by name it answers as the fcl checker on every pose, counts
// its calls, and takes no margin, since OMPL.app inflates nothing.
TEST(OmplAppFclChecker, IsARegisteredCheckerAnsweringAsFcl) {
  const Scene scene = test::spatial_scene(2, 25, 31);
  const std::unique_ptr<Checker> omplapp = make_checker("omplapp_fcl", scene, {}, "test");
  EXPECT_EQ(omplapp->name(), "omplapp_fcl");
  EXPECT_FALSE(omplapp->takes_robot_margins());
  FclChecker fcl(scene);
  const std::vector<double> poses = test::random_poses(scene, 1500, 32);
  int valid = 0;
  for (std::size_t i = 0; i < poses.size(); i += scene.state_size()) {
    const bool expected = fcl.valid(&poses[i]);
    ASSERT_EQ(omplapp->valid(&poses[i]), expected) << "pose " << i / scene.state_size();
    valid += expected;
  }
  EXPECT_GT(valid, 100);
  EXPECT_LT(valid, 1400);
  EXPECT_EQ(omplapp->stats().calls, 1500u);
  CheckerOptions inflated;
  inflated.margin = 0.1;
  try {
    make_checker("omplapp_fcl", scene, inflated, "test");
    ADD_FAILURE() << "omplapp_fcl took a margin";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checker omplapp_fcl has no option margin"), std::string::npos) << e.what();
  }
}

// The contract: the same answer as FCL called the OMPL.app way, on every
// pose; the clearance test must have cleared some poses, and the poses must
// include free and colliding ones.
TEST(FclChecker, AnswersExactlyAsOmplAppFclOnEveryPose) {
  for (auto& [name, scene] : scene_cases()) {
    peers::OmplAppFclChecker peer(scene);
    CheckerOptions eager;
    eager.clearance_field = ClearanceFieldMode::kOn;
    FclChecker checker(scene, eager);
    CheckerOptions no_field;
    no_field.clearance_field = ClearanceFieldMode::kOff;
    FclChecker plain(scene, no_field);
    const std::vector<double> poses = test::random_poses(scene, 3000, 21);
    int valid = 0;
    for (std::size_t i = 0; i < poses.size(); i += scene.state_size()) {
      const bool expected = peer.valid(&poses[i]);
      ASSERT_EQ(checker.valid(&poses[i]), expected) << name << " pose " << i / scene.state_size();
      ASSERT_EQ(plain.valid(&poses[i]), expected) << name << " pose " << i / scene.state_size();
      valid += expected;
    }
    EXPECT_GT(valid, 100) << name;
    EXPECT_LT(valid, 2900) << name;
    if (!scene.obstacles.mesh.empty()) {
      EXPECT_GT(checker.stats().certified_free, 300u) << name;
      // (Fewer since traversals got cheaper: the gate keeps the field less.)
      EXPECT_GT(checker.stats().certified_contact, 50u) << name;
      EXPECT_LT(checker.stats().narrow_phase, plain.stats().narrow_phase) << name;
    }
    EXPECT_LT(checker.stats().narrow_phase, peer.stats().narrow_phase) << name;
    EXPECT_EQ(checker.stats().calls, 3000u);
    EXPECT_EQ(checker.stats().out_of_bounds, peer.stats().out_of_bounds);
    EXPECT_GT(checker.stats().out_of_bounds, 0u);
    EXPECT_EQ(checker.stats().invalid, static_cast<std::uint64_t>(3000 - valid));
  }
}

// A robot of many separate pieces (as CAD exports are: 60 small blobs and
// boxes along a hook) in a world of a few thousand triangles, the case where
// per-part clearance tests cost more than they save.
Scene many_part_scene(std::uint64_t seed) {
  Rng rng(seed);
  Scene scene = test::spatial_scene(0, 60, seed);
  Geometry robot;
  for (int i = 0; i < 60; ++i) {
    const double a = 0.1 * i;
    const Vec3 c(1.5 * std::cos(a), 1.5 * std::sin(a), 0.05 * i);
    if (i % 2 == 0) {
      robot.add_mesh(test::blob_mesh(rng, 0.15, 4), Eigen::Isometry3d(Eigen::Translation3d(c)));
    } else {
      robot.add_box(c - Vec3::Constant(0.1), c + Vec3::Constant(0.1));
    }
  }
  scene.robots.push_back(std::move(robot));
  return scene;
}

// Poses of a random walk: consecutive states are close, as a planner's
// checks along a motion or around a tree vertex are.
std::vector<double> random_walk(const Scene& scene, int count, std::uint64_t seed, double step) {
  Rng rng(seed);
  std::vector<double> states = test::random_poses(scene, 1, seed, 0.0);
  const int n = scene.state_size();
  states.resize(static_cast<std::size_t>(count) * n);
  for (int c = 1; c < count; ++c) {
    double* s = states.data() + static_cast<std::size_t>(c) * n;
    const double* prev = s - n;
    for (int a = 0; a < 3; ++a)
      s[a] = std::clamp(prev[a] + rng.uniform(-step, step), scene.bounds.min()[a], scene.bounds.max()[a]);
    Eigen::Quaterniond q(prev[6], prev[3], prev[4], prev[5]);
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(rng.uniform(-step, step),
                                                 Vec3(rng.normal(), rng.normal(), rng.normal()).normalized()));
    q.normalize();
    s[3] = q.x(), s[4] = q.y(), s[5] = q.z(), s[6] = q.w();
  }
  return states;
}

TEST(FclChecker, ManyPartRobotsAndCoherentSequencesAnswerAsFcl) {
  const Scene scene = many_part_scene(61);
  ASSERT_GT(scene.obstacles.mesh.triangle_count(), 1000u);
  peers::OmplAppFclChecker peer(scene);
  FclChecker checker(scene);
  for (const auto& poses : {test::random_poses(scene, 2000, 62), random_walk(scene, 3000, 63, 0.05)}) {
    int valid = 0;
    for (std::size_t i = 0; i < poses.size(); i += scene.state_size()) {
      const bool expected = peer.valid(&poses[i]);
      ASSERT_EQ(checker.valid(&poses[i]), expected) << "pose " << i / scene.state_size();
      valid += expected;
    }
    const int count = static_cast<int>(poses.size() / scene.state_size());
    EXPECT_GT(valid, count / 50);
    EXPECT_LT(valid, count - count / 50);
  }
  // The traversal ran FCL's tests, and fewer box tests than FCL would (some
  // pairs are set apart by their spheres, and a persisting contact is found
  // by its witness first).
  EXPECT_GT(checker.stats().box_tests, 0u);
  EXPECT_GT(checker.stats().triangle_tests, 0u);
  EXPECT_GT(checker.stats().sphere_rejects, 0u);
}

// The states a tree planner checks on a large world: motions from the
// problem's start (every tenth motion from the middle state of the one
// before, free or not: only answers are compared) to random poses, each
// checked end first and then by bisection, as the local planner and OMPL's
// DiscreteMotionValidator order them. On these worlds a query starts from
// the world's start cut listed for the robot's cell (collision/cut_grid.hpp)
// or from the last query's front; either way every answer is FCL's.
std::vector<double> planner_states(const Problem& problem, int motions, std::uint64_t seed) {
  const Scene& scene = *problem.scene;
  const std::vector<double> targets = test::random_poses(scene, motions, seed, 0.0);
  std::vector<double> out;
  std::vector<double> from = problem.start;
  constexpr int kSegments = 16;
  for (int m = 0; m < motions; ++m) {
    const double* to = &targets[static_cast<std::size_t>(m) * 7];
    const Eigen::Quaterniond qa(from[6], from[3], from[4], from[5]), qb(to[6], to[3], to[4], to[5]);
    auto add = [&](int i) {
      const double t = double(i) / kSegments;
      const Eigen::Quaterniond q = qa.slerp(t, qb);
      for (int a = 0; a < 3; ++a) out.push_back((1 - t) * from[a] + t * to[a]);
      for (double c : {q.x(), q.y(), q.z(), q.w()}) out.push_back(c);
    };
    add(kSegments);
    std::vector<std::pair<int, int>> halves{{1, kSegments - 1}};
    for (std::size_t h = 0; h < halves.size(); ++h) {
      const auto [lo, hi] = halves[h];
      const int mid = (lo + hi) / 2;
      add(mid);
      if (lo < mid) halves.push_back({lo, mid - 1});
      if (hi > mid) halves.push_back({mid + 1, hi});
    }
    // Every tenth motion starts at the middle of the last one (t = 8/16,
    // the second state checked).
    if (m % 10 == 9) from.assign(out.end() - 7 * (kSegments - 1), out.end() - 7 * (kSegments - 2));
  }
  return out;
}

TEST(FclChecker, AnswersAsFclOnAPlannersStatesInLargeWorlds) {
  for (const char* name : {"spiral", "apartment", "bug_trap"}) {
    SCOPED_TRACE(name);
    const Problem problem = load_omplapp_problem(std::string(NNCD_DATA_DIR) + "/problems/" + name + ".cfg");
    const Scene& scene = *problem.scene;
    ASSERT_GT(scene.obstacles.mesh.triangle_count(), 5000u);
    peers::OmplAppFclChecker peer(scene);
    FclChecker lazy(scene);
    CheckerOptions no_field;
    no_field.clearance_field = ClearanceFieldMode::kOff;
    FclChecker plain(scene, no_field);
    // The grid is in use on these worlds (and absent on a small one, below).
    EXPECT_GT(lazy.start_cut_bytes(), 0u);
    EXPECT_EQ(lazy.start_cut_bytes(), plain.start_cut_bytes());
    std::vector<double> states = planner_states(problem, 250, 91);
    // Uniform poses, and a random walk of small steps: consecutive queries
    // then start from the last one's front, within a grid cell or across
    // into the next.
    for (const auto& more : {test::random_poses(scene, 1000, 92), random_walk(scene, 1500, 93, 0.03)})
      states.insert(states.end(), more.begin(), more.end());
    int valid = 0, count = 0;
    for (std::size_t i = 0; i < states.size(); i += 7, ++count) {
      const bool expected = peer.valid(&states[i]);
      ASSERT_EQ(plain.valid(&states[i]), expected) << "state " << count;
      ASSERT_EQ(lazy.valid(&states[i]), expected) << "state " << count;
      valid += expected;
    }
    EXPECT_GT(valid, count / 20);
    EXPECT_LT(valid, count - count / 20);
  }
  const Problem small = load_omplapp_problem(std::string(NNCD_DATA_DIR) + "/problems/l_slot.cfg");
  EXPECT_EQ(FclChecker(*small.scene).start_cut_bytes(), 0u);
}

// The clearance test is skipped where it keeps failing to decide and kept
// where it decides: a robot in a dense world mostly near obstacles, against
// one in a nearly empty world. Answers are FCL's either way.
TEST(FclChecker, ClearanceTestIsSkippedWhereItDoesNotPay) {
  const Scene sparse = test::spatial_scene(1, 3, 71);
  const Scene dense = many_part_scene(72);
  for (const Scene* scene : {&sparse, &dense}) {
    peers::OmplAppFclChecker peer(*scene);
    CheckerOptions eager;
    eager.clearance_field = ClearanceFieldMode::kOn;
    FclChecker checker(*scene, eager);
    const std::vector<double> poses = random_walk(*scene, 6000, 73, 0.02);
    for (std::size_t i = 0; i < poses.size(); i += scene->state_size())
      ASSERT_EQ(checker.valid(&poses[i]), peer.valid(&poses[i]));
    const CheckStats& st = checker.stats();
    const double decided = double(st.certified_free + st.certified_contact) / double(st.calls - st.out_of_bounds);
    if (scene == &sparse) {
      EXPECT_GT(decided, 0.5);  // far from everything: the field answers most checks
    } else {
      EXPECT_LT(decided, 0.3);
      EXPECT_GT(st.narrow_phase, st.calls / 2);
    }
  }
}

// A lazy field is bought once the world traversals have cost what it costs
// (in the gate's counted weights): never on a run too short to pay for it,
// at the same check on every run of the same sequence, and the answers are
// FCL's before, at and after it.
TEST(FclChecker, LazyFieldIsBuiltOnceTraversalsHaveCostAsMuch) {
  const Scene scene = test::spatial_scene(1, 30, 81);
  const std::vector<double> poses = random_walk(scene, 6000, 82, 0.05);
  const int n = scene.state_size();
  peers::OmplAppFclChecker peer(scene);
  CheckerOptions cheap;  // a 25^3-vertex field: priced at a few thousand traversals here
  cheap.field_cells = 24;
  CheckerOptions dear = cheap;  // the default budget: far more than this run spends
  dear.field_cells = 0;
  FclChecker lazy(scene, cheap), again(scene, cheap), never(scene, dear);
  EXPECT_FALSE(lazy.field_built());
  EXPECT_EQ(lazy.field_seconds(), 0.0);
  std::size_t built_at = 0;
  std::uint64_t lookups_before = 0;
  for (std::size_t i = 0; i * n < poses.size(); ++i) {
    const double* pose = &poses[i * n];
    const bool expected = peer.valid(pose);
    ASSERT_EQ(lazy.valid(pose), expected) << "pose " << i;
    ASSERT_EQ(again.valid(pose), expected) << "pose " << i;
    ASSERT_EQ(never.valid(pose), expected) << "pose " << i;
    ASSERT_EQ(again.field_built(), lazy.field_built()) << "pose " << i;
    if (built_at == 0 && lazy.field_built()) {
      built_at = i + 1;
      lookups_before = lazy.stats().field_lookups;
    }
  }
  EXPECT_GT(built_at, 100u);  // not at set-up, but within the run
  EXPECT_EQ(lookups_before, 0u);
  EXPECT_GT(lazy.field_seconds(), 0.0);
  EXPECT_GT(lazy.stats().field_lookups, 0u);  // and used from then on
  EXPECT_EQ(lazy.stats().field_lookups, again.stats().field_lookups);
  EXPECT_EQ(lazy.stats().certified_free, again.stats().certified_free);
  EXPECT_EQ(lazy.stats().narrow_phase, again.stats().narrow_phase);
  EXPECT_FALSE(never.field_built());
  EXPECT_EQ(never.stats().certified_free, 0u);
  EXPECT_EQ(never.stats().field_lookups, 0u);

  CheckerOptions off;
  off.clearance_field = ClearanceFieldMode::kOff;
  EXPECT_FALSE(FclChecker(scene, off).field_built());
  CheckerOptions on;
  on.clearance_field = ClearanceFieldMode::kOn;
  const FclChecker eager(scene, on);
  EXPECT_TRUE(eager.field_built());
  EXPECT_GT(eager.field_seconds(), 0.0);
}

TEST(FclChecker, EveryBoundingVolumeGivesTheSameAnswers) {
  const Scene scene = test::spatial_scene(2, 20, 31);
  FclChecker reference(scene);
  const std::vector<double> poses = test::random_poses(scene, 1000, 32);
  for (BvKind bv : {BvKind::kOBB, BvKind::kRSS, BvKind::kKIOS, BvKind::kAABB}) {
    CheckerOptions options;
    options.bv = bv;
    FclChecker other(scene, options);
    for (std::size_t i = 0; i < poses.size(); i += scene.state_size())
      ASSERT_EQ(other.valid(&poses[i]), reference.valid(&poses[i])) << bv_kind_name(bv) << " pose " << i;
  }
}

// A 1 x 1 x 1 box robot at the origin, a wall at x in [2, 3]: the gap from
// the robot (x up to 0.5) to the wall is 1.5 + dx.
TEST(FclChecker, MarginIsTheDistanceBelowWhichRobotsCollide) {
  Scene scene;
  scene.bounds = Eigen::AlignedBox3d(Vec3::Constant(-10), Vec3::Constant(10));
  scene.obstacles.add_box(Vec3(2, -5, -5), Vec3(3, 5, 5));
  Geometry robot;
  robot.add_box(Vec3::Constant(-0.5), Vec3::Constant(0.5));
  scene.robots = {robot, robot};
  const double state[14] = {0, 0, 0, 0, 0, 0, 1, -3, 0, 0, 0, 0, 0, 1};  // robots 2 apart: gap 2
  for (ClearanceFieldMode field : {ClearanceFieldMode::kOn, ClearanceFieldMode::kLazy, ClearanceFieldMode::kOff}) {
    for (BvKind bv : {BvKind::kOBBRSS, BvKind::kRSS, BvKind::kKIOS}) {
      auto check = [&](double margin) {
        CheckerOptions options;
        options.margin = margin;
        options.bv = bv;
        options.clearance_field = field;
        FclChecker checker(scene, options);
        return checker.valid(state);
      };
      EXPECT_TRUE(check(0.0));
      EXPECT_TRUE(check(0.99));   // robot-robot gap 2 > 2 x 0.99, wall gap 1.5
      EXPECT_FALSE(check(1.01));  // robot-robot: 2 < 2.02
      scene.robots.pop_back();
      EXPECT_TRUE(check(1.49));
      EXPECT_FALSE(check(1.51));
      scene.robots.push_back(robot);
    }
  }
  CheckerOptions obb;
  obb.bv = BvKind::kOBB;
  obb.margin = 0.1;
  EXPECT_THROW(FclChecker(scene, obb), InputError);
}

TEST(FclChecker, BoundsAreCheckedFirstAndCounted) {
  const Scene scene = test::spatial_scene(1, 5, 41);
  FclChecker checker(scene);
  double state[7] = {5, 5, 10.0000001, 0, 0, 0, 1};
  EXPECT_FALSE(checker.valid(state));
  state[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(checker.valid(state));
  EXPECT_EQ(checker.stats().out_of_bounds, 2u);
  EXPECT_EQ(checker.stats().narrow_phase, 0u);
  EXPECT_EQ(checker.stats().calls, 2u);
  checker.reset_stats();
  EXPECT_EQ(checker.stats().calls, 0u);
}

TEST(FclChecker, RejectsRobotsWithoutTriangles) {
  Scene scene = test::spatial_scene(1, 3, 1);
  scene.robots.emplace_back();
  EXPECT_THROW(FclChecker{scene}, InputError);
  EXPECT_EQ(parse_bv_kind("obbrss"), BvKind::kOBBRSS);
  EXPECT_THROW(parse_bv_kind("sphere"), InputError);
}

TEST(FclChecker, ValidAllocatesNothing) {
  const Scene scene = test::spatial_scene(3, 20, 51);
  FclChecker checker(scene);
  const std::vector<double> poses = test::random_poses(scene, 500, 52);
  int valid = 0;
  for (std::size_t i = 0; i < poses.size(); i += scene.state_size()) valid += checker.valid(&poses[i]);  // warm up
  const auto before = test::allocation_count();
  for (std::size_t i = 0; i < poses.size(); i += scene.state_size()) valid += checker.valid(&poses[i]);
  EXPECT_EQ(test::allocation_count(), before);
  EXPECT_GT(valid, 0);
}

}  // namespace
}  // namespace nncd
