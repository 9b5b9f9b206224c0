// The paper's scenarios: known-answer poses under every checker each one
// supports, spec parsing and its errors, determinism by seed, m as the
// parameters grow (and the polygons' prefix property), and OBJ export.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "nncd/collision/checker_registry.hpp"
#include "nncd/core/error.hpp"
#include "nncd/core/format.hpp"
#include "nncd/core/rng.hpp"
#include "nncd/scenario/problem_space.hpp"
#include "nncd/scenario/scenario.hpp"
#include "nncd/space/spec.hpp"

namespace nncd {
namespace {

using State = std::vector<double>;

// Every registered checker of rigid-body scenes, and those a scene of convex
// parts (not boxes) can use: a new checker is tested here by its entry.
std::vector<std::string> scene_checkers(bool boxes) {
  std::vector<std::string> out;
  for (const CheckerEntry& e : checkers().entries())
    if (e.make_scene != nullptr && (boxes || !e.info.has("needs:boxes"))) out.push_back(e.info.name);
  return out;
}
const std::vector<std::string> kRigidKinds = scene_checkers(true);
const std::vector<std::string> kConvexKinds = scene_checkers(false);

struct Pose {
  const char* what;
  State state;
  bool valid;
};

// Every pose under every kind, each answer reported with its pose and kind.
void expect_answers(const Problem& problem, const std::vector<std::string>& kinds, const std::vector<Pose>& poses,
                    const CheckerOptions& options = {}) {
  for (const std::string& kind : kinds) {
    const auto checker = problem.make_checker(kind, options);
    for (const Pose& pose : poses) {
      ASSERT_EQ(pose.state.size(), static_cast<std::size_t>(checker->state_size())) << pose.what;
      EXPECT_EQ(checker->valid(pose.state.data()), pose.valid) << problem.name << ", " << kind << ": " << pose.what;
    }
  }
}

// Robot `robot`'s pose in `state` replaced by `pose`.
State with_pose(State state, int robot, const State& pose) {
  std::copy(pose.begin(), pose.end(), state.begin() + robot * static_cast<std::ptrdiff_t>(pose.size()));
  return state;
}

// Whether some point of the straight line from start to goal is invalid.
bool straight_line_collides(const Problem& problem, const std::string& kind) {
  const auto checker = problem.make_checker(kind);
  State q(problem.start.size());
  for (int i = 0; i <= 1000; ++i) {
    const double t = i / 1000.0;
    for (std::size_t j = 0; j < q.size(); ++j) q[j] = (1 - t) * problem.start[j] + t * problem.goal[j];
    // Quaternions are interpolated linearly and renormalised (no scenario
    // goes to the antipode of its start rotation).
    if (problem.scene && problem.scene->pose == PoseKind::kSpatial)
      for (int r = 0; r < problem.scene->robot_count(); ++r) {
        double* p = q.data() + 7 * r + 3;
        const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + p[3] * p[3]);
        for (int k = 0; k < 4; ++k) p[k] /= n;
      }
    if (!checker->valid(q.data())) return true;
  }
  return false;
}

bool same_geometry(const Geometry& a, const Geometry& b) {
  if (a.mesh.vertices != b.mesh.vertices || a.mesh.triangles != b.mesh.triangles) return false;
  if (a.convex_parts.size() != b.convex_parts.size() || a.boxes.size() != b.boxes.size()) return false;
  for (std::size_t i = 0; i < a.convex_parts.size(); ++i)
    if (a.convex_parts[i].points != b.convex_parts[i].points) return false;
  return true;
}

bool same_problem(const Problem& a, const Problem& b) {
  if (a.name != b.name || a.space() != b.space() || a.start != b.start || a.goal != b.goal || a.lower != b.lower ||
      a.upper != b.upper)
    return false;
  if (a.hypercube.has_value() != b.hypercube.has_value() || a.scene.has_value() != b.scene.has_value()) return false;
  if (a.hypercube)
    return a.hypercube->dimension == b.hypercube->dimension && a.hypercube->lower == b.hypercube->lower &&
           a.hypercube->upper == b.hypercube->upper;
  if (a.robot_bounds.size() != b.robot_bounds.size()) return false;
  for (std::size_t i = 0; i < a.robot_bounds.size(); ++i)
    if (a.robot_bounds[i].lower != b.robot_bounds[i].lower || a.robot_bounds[i].upper != b.robot_bounds[i].upper)
      return false;
  if (!same_geometry(a.scene->obstacles, b.scene->obstacles)) return false;
  if (a.scene->robots.size() != b.scene->robots.size()) return false;
  for (std::size_t r = 0; r < a.scene->robots.size(); ++r)
    if (!same_geometry(a.scene->robots[r], b.scene->robots[r])) return false;
  return a.scene->bounds.min() == b.scene->bounds.min() && a.scene->bounds.max() == b.scene->bounds.max();
}

// --- Known answers ----------------------------------------------------------

TEST(Hypercube, KnownAnswers) {
  const Problem p = make_scenario("hypercube:d=2,mu=0.25");  // obstacle [0.25, 0.75]^2
  ASSERT_TRUE(p.hypercube);
  EXPECT_DOUBLE_EQ(p.hypercube->lower, 0.25);
  EXPECT_DOUBLE_EQ(p.hypercube->upper, 0.75);
  const std::vector<Pose> poses = {
      {"start", p.start, true},
      {"goal", p.goal, true},
      {"centre of the obstacle", {0.5, 0.5}, false},
      {"inside the obstacle near its corner", {0.26, 0.26}, false},
      {"beside the obstacle", {0.2, 0.5}, true},
      {"out of bounds", {1.1, 0.5}, false},
      {"out of bounds (negative)", {-0.01, 0.0}, false},
  };
  // The hypercube has its own checker; a rigid-body checker is refused, not
  // silently replaced by it.
  expect_answers(p, {"hypercube", ""}, poses);
  EXPECT_EQ(p.make_checker()->name(), "hypercube");
  EXPECT_EQ(p.default_checker(), "hypercube");
  for (const std::string& kind : kRigidKinds) {
    try {
      p.make_checker(kind);
      ADD_FAILURE() << kind << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("checker " + kind + " does not check the hypercube (expected: hypercube)"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_TRUE(straight_line_collides(p, "hypercube"));
}

TEST(Hypercube, MeasureAndDimension) {
  const Problem p = make_scenario("hypercube:d=8,mu=0.5");
  const double side = std::pow(0.5, 1.0 / 8);
  EXPECT_NEAR(std::pow(p.hypercube->upper - p.hypercube->lower, 8), 0.5, 1e-12);
  const State centre(8, 0.5), outside(8, 0.5 - side / 2 - 0.01);
  expect_answers(p, {"hypercube"},
                 {{"start", p.start, true},
                  {"goal", p.goal, true},
                  {"centre", centre, false},
                  {"just outside along the diagonal", outside, true}});
  EXPECT_EQ(p.space(), "R8");
  EXPECT_EQ(p.state_size(), 8);
  EXPECT_EQ(p.triangle_count(), 16u);  // 2d facets
  EXPECT_EQ(p.lower, State(8, 0.0));
  EXPECT_EQ(p.upper, State(8, 1.0));
}

TEST(Hypercube, MuZeroHasNoObstacle) {
  const Problem p = make_scenario("hypercube:d=4,mu=0");
  expect_answers(p, {"hypercube"},
                 {{"start", p.start, true}, {"goal", p.goal, true}, {"exact centre", State(4, 0.5), true}});
  EXPECT_FALSE(straight_line_collides(p, "hypercube"));
  EXPECT_EQ(p.triangle_count(), 0u);
}

TEST(Grid3d, KnownAnswers) {
  const Problem p = make_scenario("grid3d");  // cells=4: nodes 0..4 on each axis
  ASSERT_TRUE(p.scene);
  const Scene& s = *p.scene;
  ASSERT_EQ(s.robot_count(), 2);
  ASSERT_EQ(s.obstacles.boxes.size(), 64u);
  // Cube 0 is the cell (0,0,0); a robot centred on its -x face crosses it.
  const Box& cube = s.obstacles.boxes[0];
  const Vec3 c = 0.5 * (cube.lower + cube.upper);
  const double half_turn_z = std::sqrt(0.5);  // quaternion of 90 degrees about z
  const std::vector<Pose> poses = {
      {"start", p.start, true},
      {"goal", p.goal, true},
      {"robot 0 across cube (0,0,0)'s -x face", with_pose(p.start, 0, {cube.lower.x(), c.y(), c.z(), 0, 0, 0, 1}),
       false},
      {"both in corridors at nodes (1,1,1), (2,2,2)",
       with_pose(with_pose(p.start, 0, {1, 1, 1, 0, 0, 0, 1}), 1, {2, 2, 2, 0, 0, 0, 1}), true},
      {"robot 1 crossing robot 0 at the origin", with_pose(p.start, 1, {0, 0, 0, 0, 0, half_turn_z, half_turn_z}),
       false},
      {"both at the centre node",
       with_pose(with_pose(p.start, 0, {2, 2, 2, 0, 0, 0, 1}), 1, {2, 2, 2, 0, 0, half_turn_z, half_turn_z}), false},
      {"robot 0 out of bounds", with_pose(p.start, 0, {-0.5, 0, 0, 0, 0, 0, 1}), false},
  };
  expect_answers(p, kRigidKinds, poses);
  for (const std::string& kind : kRigidKinds) EXPECT_TRUE(straight_line_collides(p, kind)) << kind;
}

TEST(Grid3d, ExtremeJitterKeepsNodesFree) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Grid3dParams params;
    params.cells = 3;
    params.jitter = Grid3dParams::kMaxJitter;
    params.seed = seed;
    const Problem p = make_grid3d(params);
    const double half_turn_z = std::sqrt(0.5);
    // Every node, both robots' axis-aligned poses, robot 1 parked at the far corner.
    const auto checker = p.make_checker("box");
    for (int i = 0; i <= 3; ++i)
      for (int j = 0; j <= 3; ++j)
        for (int k = 0; k <= 3; ++k) {
          if (i + j + k >= 8) continue;  // near robot 1
          for (const State& pose : {State{double(i), double(j), double(k), 0, 0, 0, 1},
                                    State{double(i), double(j), double(k), 0, 0, half_turn_z, half_turn_z}}) {
            const State q = with_pose(p.start, 0, pose);
            EXPECT_TRUE(checker->valid(q.data())) << "seed " << seed << " node " << i << j << k;
          }
        }
  }
}

TEST(Cubicles, KnownAnswers) {
  const Problem p = make_scenario("cubicles:robots=2");
  ASSERT_TRUE(p.scene);
  ASSERT_EQ(p.scene->robot_count(), 2);
  const double h = std::sqrt(0.5);
  const std::vector<Pose> poses = {
      {"start", p.start, true},
      {"goal", p.goal, true},
      {"robot 0 across partition 1 of section 0 (x = 2.5)", with_pose(p.start, 0, {2.5, 3.0, 1.0, 0, 0, 0, 1}), false},
      {"robot 0 in the slot over partition 1, under its beam", with_pose(p.start, 0, {2.5, 4.0, 2.25, 0, 0, 0, 1}),
       true},
      {"robot 0 into the beam over partition 1", with_pose(p.start, 0, {2.5, 4.0, 2.5, 0, 0, 0, 1}), false},
      {"robot 0 through the wall between sections 0 and 1", with_pose(p.start, 0, {10.0, 4.0, 1.0, 0, 0, 0, 1}), false},
      {"robot 0 in the doorway between sections 0 and 1", with_pose(p.start, 0, {10.0, 1.2, 1.0, 0, 0, 0, 1}), true},
      {"robot 1 crossing robot 0 at its start", with_pose(p.start, 1, {1.2, 4.0, 1.0, 0, 0, h, h}), false},
      {"robot 0 out of bounds (above the ceiling)", with_pose(p.start, 0, {1.2, 4.0, 3.5, 0, 0, 0, 1}), false},
  };
  expect_answers(p, kRigidKinds, poses);
  for (const std::string& kind : kRigidKinds) EXPECT_TRUE(straight_line_collides(p, kind)) << kind;
}

TEST(Cubicles, EveryRobotCountIsFree) {
  for (int l = 1; l <= CubiclesParams::kMaxRobots; ++l) {
    const Problem p = make_cubicles({l});
    EXPECT_EQ(p.state_size(), 7 * l);
    EXPECT_EQ(p.space(), l == 1 ? "SE3" : "SE3^" + std::to_string(l));
    expect_answers(p, kRigidKinds, {{"start", p.start, true}, {"goal", p.goal, true}});
  }
}

TEST(Cubicles, UnfurnishedKeepsTheWallsOnly) {
  const Problem furnished = make_scenario("cubicles:robots=2");
  const Problem open = make_scenario("cubicles:robots=2,furniture=0");
  EXPECT_EQ(open.name, "cubicles:furniture=0,robots=2");
  EXPECT_EQ(make_scenario("cubicles:furniture=1,robots=2").name, "cubicles:robots=2");
  EXPECT_EQ(open.start, furnished.start);
  EXPECT_EQ(open.goal, furnished.goal);
  EXPECT_LT(open.triangle_count(), furnished.triangle_count());
  // Where partition 1 of section 0 stands (x = 2.5) is free without furniture;
  // the walls and their doorways stay.
  const std::vector<Pose> poses = {
      {"start", open.start, true},
      {"goal", open.goal, true},
      {"robot 0 where partition 1 stands", with_pose(open.start, 0, {2.5, 3.0, 1.0, 0, 0, 0, 1}), true},
      {"robot 0 where the desk of the second bay stands", with_pose(open.start, 0, {2.9, 1.2, 0.5, 0, 0, 0, 1}), true},
      {"robot 0 through the wall between sections 0 and 1", with_pose(open.start, 0, {10.0, 4.0, 1.0, 0, 0, 0, 1}),
       false},
      {"robot 0 in the doorway between sections 0 and 1", with_pose(open.start, 0, {10.0, 1.2, 1.0, 0, 0, 0, 1}), true},
  };
  expect_answers(open, kRigidKinds, poses);
  EXPECT_THROW(make_scenario("cubicles:furniture=2"), InputError);
}

// scale=s is the same problem in other units: every pose's answer at scale 1
// is the answer of the pose with its translation times s, under every checker.
TEST(Cubicles, ScaleMultipliesEveryLength) {
  const Problem unit = make_scenario("cubicles:robots=2");
  for (const double s : {25.0, 0.5}) {
    const Problem scaled = make_scenario("cubicles:robots=2,scale=" + format_number(s));
    EXPECT_EQ(scaled.triangle_count(), unit.triangle_count());
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(scaled.upper[i], s * unit.upper[i]);
      EXPECT_DOUBLE_EQ(scaled.lower[i], s * unit.lower[i]);
    }
    const auto scale_pose = [s](State q) {
      for (std::size_t r = 0; r < q.size(); r += 7)
        for (std::size_t k = 0; k < 3; ++k) q[r + k] *= s;
      return q;
    };
    for (std::size_t j = 0; j < unit.start.size(); ++j) {
      EXPECT_DOUBLE_EQ(scaled.start[j], scale_pose(unit.start)[j]) << j;
      EXPECT_DOUBLE_EQ(scaled.goal[j], scale_pose(unit.goal)[j]) << j;
    }
    Rng rng(3);
    for (const std::string& kind : kRigidKinds) {
      const auto a = unit.make_checker(kind), b = scaled.make_checker(kind);
      int invalid = 0, valid = 0;
      for (int i = 0; i < 600; ++i) {
        State q(unit.start.size());
        for (std::size_t r = 0; r < q.size(); r += 7) {
          for (std::size_t k = 0; k < 3; ++k) q[r + k] = rng.uniform(unit.lower[k], unit.upper[k]);
          double n = 0.0;
          for (std::size_t k = 3; k < 7; ++k) n += (q[r + k] = rng.normal()) * q[r + k];
          for (std::size_t k = 3; k < 7; ++k) q[r + k] /= std::sqrt(n);
        }
        const bool answer = a->valid(q.data());
        EXPECT_EQ(b->valid(scale_pose(q).data()), answer) << kind << " at scale " << s << ", pose " << i;
        (answer ? valid : invalid) += 1;
      }
      EXPECT_GT(valid, 0) << kind;
      EXPECT_GT(invalid, 0) << kind;
    }
  }
}

// sections=1: robot i's translation is bounded by its own section, inside
// the floor, and its start and goal lie in it; the typed space samples and
// measures those boxes.
TEST(Cubicles, SectionsBoundEachRobotByItsOwnSection) {
  for (const int l : {1, 3, 6}) {
    const Problem floor = make_cubicles({.robots = l, .scale = 25.0});
    const Problem own = make_cubicles({.robots = l, .sections = true, .scale = 25.0});
    EXPECT_TRUE(floor.robot_bounds.empty());
    ASSERT_EQ(own.robot_bounds.size(), static_cast<std::size_t>(l));
    EXPECT_EQ(own.lower, floor.lower);
    EXPECT_EQ(own.upper, floor.upper);
    for (int i = 0; i < l; ++i) {
      const Problem::Box box = own.robot_box(i);
      EXPECT_EQ(floor.robot_box(i).lower, floor.lower);
      for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_GE(box.lower[k], own.lower[k]);
        EXPECT_LE(box.upper[k], own.upper[k]);
        EXPECT_DOUBLE_EQ(box.upper[k] - box.lower[k], 25.0 * (k == 0 ? 10.0 : k == 1 ? 8.0 : 3.0));
        for (const State* q : {&own.start, &own.goal}) {
          EXPECT_GT((*q)[7 * i + k], box.lower[k]);
          EXPECT_LT((*q)[7 * i + k], box.upper[k]);
        }
      }
      for (int j = 0; j < i; ++j) {  // sections do not overlap
        const Problem::Box other = own.robot_box(j);
        bool apart = false;
        for (std::size_t k = 0; k < 3; ++k)
          apart = apart || box.lower[k] >= other.upper[k] || other.lower[k] >= box.upper[k];
        EXPECT_TRUE(apart) << i << " " << j;
      }
    }
    EXPECT_THROW(own.robot_box(l), std::out_of_range);
    with_problem_space(own, [&](const auto& space) {
      with_problem_space(floor, [&](const auto& whole) {
        const double section = 25.0 * std::sqrt(10.0 * 10.0 + 8.0 * 8.0 + 3.0 * 3.0);
        const double all = 25.0 * std::sqrt(30.0 * 30.0 + 16.0 * 16.0 + 3.0 * 3.0);
        EXPECT_NEAR(space.extent(), whole.extent() - l * (all - section), 1e-9 * whole.extent());
        EXPECT_NEAR(space.measure() / whole.measure(), std::pow(1.0 / 6.0, l), 1e-9);
      });
      Rng rng(11);
      State q(static_cast<std::size_t>(space.state_size()));
      for (int n = 0; n < 500; ++n) {
        space.sample(rng, q.data());
        for (int i = 0; i < l; ++i)
          for (std::size_t k = 0; k < 3; ++k) {
            ASSERT_GE(q[7 * i + k], own.robot_box(i).lower[k]);
            ASSERT_LE(q[7 * i + k], own.robot_box(i).upper[k]);
          }
      }
    });
  }
  const Problem named = make_scenario("cubicles:sections=1,robots=3,scale=25,furniture=0");
  EXPECT_EQ(named.name, "cubicles:furniture=0,robots=3,scale=25,sections=1");
  EXPECT_TRUE(same_problem(named, make_scenario(named.name)));
  EXPECT_EQ(make_scenario("cubicles:sections=0,scale=1").name, "cubicles:robots=2");
}

TEST(RandomPolygons, KnownAnswers) {
  const Problem p = make_scenario("random_polygons");  // 50 polygons, 8 robots
  ASSERT_TRUE(p.scene);
  const Scene& s = *p.scene;
  ASSERT_EQ(s.robot_count(), 8);
  ASSERT_EQ(s.pose, PoseKind::kPlanar);
  ASSERT_EQ(s.obstacles.convex_parts.size(), 50u);
  // A robot centred on a vertex of polygon 0 crosses two of its sides.
  const Vec3& v = s.obstacles.convex_parts[0].points[0];
  const std::vector<Pose> poses = {
      {"start", p.start, true},
      {"goal", p.goal, true},
      {"robot 0 on a vertex of polygon 0", with_pose(p.start, 0, {v.x(), v.y(), 0.3}), false},
      {"robot 1 crossing robot 0 at its start",
       with_pose(p.start, 1, {p.start[0], p.start[1], p.start[2] + std::numbers::pi / 2}), false},
      {"robot 0 out of bounds", with_pose(p.start, 0, {-1.0, 50.0, 0.0}), false},
  };
  expect_answers(p, kConvexKinds, poses);
  for (const std::string& kind : kConvexKinds) EXPECT_TRUE(straight_line_collides(p, kind)) << kind;
  EXPECT_THROW(p.make_checker("box"), InputError);  // polygons are not boxes
}

TEST(RandomPolygons, RobotsSitInsideTheObstacleSlab) {
  // So that FCL, which sees surfaces, sees a robot crossing a polygon's side.
  const Problem p = make_scenario("random_polygons:polygons=3,robots=2");
  const auto world = p.scene->obstacles.mesh.bounding_box();
  for (const Geometry& robot : p.scene->robots) {
    const auto box = robot.mesh.bounding_box();
    EXPECT_GT(box.min().z(), world.min().z());
    EXPECT_LT(box.max().z(), world.max().z());
  }
}

TEST(RandomPolygons, StartAndGoalFreeForEveryCount) {
  for (int robots : {1, 2, 3, 8, RandomPolygonsParams::kMaxRobots}) {
    const Problem full = make_random_polygons({RandomPolygonsParams::kMaxPolygons, robots, 7});
    const Problem none = make_random_polygons({0, robots, 7});
    for (const Problem* p : {&full, &none})
      expect_answers(*p, kConvexKinds, {{"start", p->start, true}, {"goal", p->goal, true}});
    // Each goal is the antipodal ring place of its start.
    for (int r = 0; r < robots; ++r) {
      EXPECT_NEAR(full.start[3 * r] + full.goal[3 * r], 100.0, 1e-9);
      EXPECT_NEAR(full.start[3 * r + 1] + full.goal[3 * r + 1], 100.0, 1e-9);
    }
  }
}

TEST(Scenarios, StartAndGoalKeepAMargin) {
  CheckerOptions options;
  options.margin = 0.05;
  for (const char* spec : {"grid3d", "cubicles:robots=6", "random_polygons"}) {
    const Problem p = make_scenario(spec);
    expect_answers(p, {"fcl", "ccd_gjk"}, {{"start", p.start, true}, {"goal", p.goal, true}}, options);
  }
}

// --- Specs ------------------------------------------------------------------

TEST(ScenarioSpec, DefaultsAndCanonicalNames) {
  EXPECT_EQ(make_scenario("hypercube").name, "hypercube:d=2,mu=0.25");
  EXPECT_EQ(make_scenario("grid3d").name, "grid3d:cells=4,jitter=0.05,seed=1");
  EXPECT_EQ(make_scenario("random_polygons").name, "random_polygons:polygons=50,robots=8,seed=1");
  EXPECT_EQ(make_scenario("cubicles").name, "cubicles:robots=2");
  EXPECT_EQ(make_scenario("hypercube:mu=0.5,d=3").name, "hypercube:d=3,mu=0.5");
  EXPECT_EQ(make_scenario(" grid3d : cells = 2 , seed = 9 ").name, "grid3d:cells=2,jitter=0.05,seed=9");
  EXPECT_EQ(make_scenario("hypercube:mu=0.1").name, "hypercube:d=2,mu=0.1");
  EXPECT_EQ(make_scenario("random_polygons:seed=18446744073709551615,polygons=0").name,
            "random_polygons:polygons=0,robots=8,seed=18446744073709551615");
}

TEST(ScenarioSpec, CanonicalNamesRoundTrip) {
  for (const char* spec :
       {"hypercube", "hypercube:d=64,mu=0.3", "hypercube:mu=0", "grid3d:cells=3,jitter=0.1,seed=4", "grid3d:jitter=0",
        "random_polygons:polygons=20,robots=8", "random_polygons:robots=3,seed=5", "cubicles:robots=1",
        "cubicles:robots=6", "cubicles:robots=4,furniture=0", "cubicles:furniture=1"}) {
    const Problem p = make_scenario(spec);
    const Problem q = make_scenario(p.name);
    EXPECT_TRUE(same_problem(p, q)) << spec << " -> " << p.name;
    EXPECT_NO_THROW(parse_space_spec(p.space())) << p.space();
  }
}

TEST(ScenarioSpec, ErrorsNameTheOffendingPart) {
  struct Case {
    const char* spec;
    std::vector<const char*> words;  // each must be in the message
  };
  const std::vector<Case> cases = {
      {"", {"no scenario name", "hypercube, grid3d, random_polygons, cubicles"}},
      {"grid", {"unknown scenario 'grid'", "hypercube, grid3d, random_polygons, cubicles"}},
      {"Hypercube", {"unknown scenario 'Hypercube'"}},
      {"hypercube:x=1", {"unknown key 'x'", "d, mu"}},
      {"cubicles:seed=3", {"unknown key 'seed'", "robots"}},
      {"hypercube:d=2,d=3", {"duplicate key 'd'"}},
      {"hypercube:d=abc", {"d=abc", "1..64"}},
      {"hypercube:d=2.5", {"d=2.5", "integer"}},
      {"hypercube:d=0", {"d=0", "1..64"}},
      {"hypercube:d=65", {"d=65", "1..64"}},
      {"hypercube:d=99999999999", {"d=99999999999", "1..64"}},
      {"hypercube:mu=1", {"mu=1", "[0, 1)"}},
      {"hypercube:mu=-0.1", {"mu=-0.1", "[0, 1)"}},
      {"hypercube:mu=nan", {"mu=nan", "[0, 1)"}},
      {"hypercube:mu=0.5x", {"mu=0.5x", "number"}},
      {"hypercube:d", {"'d'", "no value"}},
      {"hypercube:d=", {"'d'", "no value"}},
      {"hypercube:", {"key=value", "d, mu"}},
      {"hypercube:d=2,", {"empty item", "d, mu"}},
      {"hypercube:=2", {"unknown key ''"}},
      {"grid3d:cells=17", {"cells=17", "1..16"}},
      {"grid3d:cells=-1", {"cells=-1", "1..16"}},
      {"grid3d:jitter=0.2", {"jitter=0.2", "[0, 0.1]"}},
      {"grid3d:seed=-1", {"seed=-1"}},
      {"grid3d:seed=1e3", {"seed=1e3"}},
      {"grid3d:seed=18446744073709551616", {"seed=18446744073709551616", "out of range"}},
      {"random_polygons:polygons=76", {"polygons=76", "0..75"}},
      {"random_polygons:robots=0", {"robots=0", "1..16"}},
      {"random_polygons:robots=17", {"robots=17", "1..16"}},
      {"cubicles:robots=7", {"robots=7", "1..6"}},
      {"cubicles:robots=0", {"robots=0", "1..6"}},
      {"cubicles:sections=2", {"sections=2", "0..1"}},
      {"cubicles:scale=0", {"scale=0", "[0.001, 1000]"}},
      {"cubicles:scale=-25", {"scale=-25", "[0.001, 1000]"}},
      {"cubicles:scale=nan", {"scale=nan", "[0.001, 1000]"}},
      {"cubicles:scale=1e9", {"scale=1e+09", "[0.001, 1000]"}},
  };
  for (const Case& c : cases) {
    try {
      make_scenario(c.spec);
      ADD_FAILURE() << "no error for '" << c.spec << "'";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_NE(message.find("'" + std::string(c.spec) + "'"), std::string::npos) << message;  // the spec itself
      for (const char* word : c.words) EXPECT_NE(message.find(word), std::string::npos) << c.spec << ": " << message;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "'" << c.spec << "' threw a non-InputError: " << e.what();
    }
  }
}

TEST(ScenarioSpec, BuildersRejectBadParameters) {
  EXPECT_THROW(make_hypercube({0, 0.25}), InputError);
  EXPECT_THROW(make_hypercube({2, 1.0}), InputError);
  EXPECT_THROW(make_grid3d({0, 0.05, 1}), InputError);
  EXPECT_THROW(make_grid3d({2, -0.01, 1}), InputError);
  EXPECT_THROW(make_random_polygons({-1, 8, 1}), InputError);
  EXPECT_THROW(make_random_polygons({5, 0, 1}), InputError);
  EXPECT_THROW(make_cubicles({7}), InputError);
}

TEST(ScenarioSpec, NamesAndHelp) {
  const std::vector<std::string> names = scenario_names();
  EXPECT_EQ(names, (std::vector<std::string>{"hypercube", "grid3d", "random_polygons", "cubicles"}));
  std::istringstream help(scenario_help());
  std::string line;
  std::size_t i = 0;
  for (; std::getline(help, line); ++i) {
    ASSERT_LT(i, names.size()) << line;
    EXPECT_EQ(line.rfind(names[i] + ": ", 0), 0u) << line;
    EXPECT_NE(line.find("keys:"), std::string::npos) << line;
  }
  EXPECT_EQ(i, names.size());
}

TEST(CheckerRegistry, NamesAndErrors) {
  std::vector<std::string> rigid;
  for (const CheckerEntry& e : checkers().entries())
    if (e.make_scene != nullptr) rigid.push_back(e.info.name);
  EXPECT_EQ(rigid, kRigidKinds);  // every rigid-body checker is cross-checked in this file
  EXPECT_EQ(checkers().names().front(), "fcl");
  const Problem p = make_scenario("grid3d");
  EXPECT_EQ(p.default_checker(), "fcl");
  EXPECT_EQ(p.make_checker()->name(), p.make_checker("fcl")->name());
  EXPECT_EQ(checkers_for(*p.scene), kRigidKinds);  // boxes: every rigid-body checker applies
  EXPECT_EQ(checkers_for(*make_scenario("random_polygons").scene), kConvexKinds);
  try {
    p.make_checker("gjk");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown checker 'gjk'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fcl, box, ccd_gjk, ccd_mpr, omplapp_fcl, hypercube"), std::string::npos)
        << e.what();
  }
  try {
    p.make_checker("hypercube");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not check a rigid-body scene"), std::string::npos) << e.what();
  }
}

// --- Determinism and m ------------------------------------------------------

TEST(Scenarios, SameSeedSameProblem) {
  for (const char* spec : {"grid3d:seed=5", "random_polygons:seed=5", "cubicles:robots=3", "hypercube:d=5"})
    EXPECT_TRUE(same_problem(make_scenario(spec), make_scenario(spec))) << spec;
}

TEST(Scenarios, DifferentSeedsDifferentGeometry) {
  for (const auto& [a, b] :
       {std::pair{"grid3d:seed=1", "grid3d:seed=2"}, std::pair{"random_polygons:seed=1", "random_polygons:seed=2"}}) {
    const Problem p = make_scenario(a), q = make_scenario(b);
    EXPECT_NE(p.scene->obstacles.mesh.vertices, q.scene->obstacles.mesh.vertices) << a << " vs " << b;
  }
  // Without jitter the lattice is regular: the seed has nothing to move.
  EXPECT_EQ(make_scenario("grid3d:jitter=0,seed=1").scene->obstacles.mesh.vertices,
            make_scenario("grid3d:jitter=0,seed=2").scene->obstacles.mesh.vertices);
}

TEST(Scenarios, PolygonsArePrefixesAndMGrows) {
  const Problem full = make_random_polygons({RandomPolygonsParams::kMaxPolygons, 8, 3});
  const Geometry& all = full.scene->obstacles;
  std::size_t previous_m = 0;
  for (int k = 0; k <= RandomPolygonsParams::kMaxPolygons; ++k) {
    const Problem p = make_random_polygons({k, 8, 3});
    const Geometry& w = p.scene->obstacles;
    ASSERT_EQ(w.convex_parts.size(), static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i) ASSERT_EQ(w.convex_parts[i].points, all.convex_parts[i].points) << k << " " << i;
    ASSERT_LE(w.mesh.vertices.size(), all.mesh.vertices.size());
    EXPECT_TRUE(std::equal(w.mesh.vertices.begin(), w.mesh.vertices.end(), all.mesh.vertices.begin())) << k;
    EXPECT_TRUE(std::equal(w.mesh.triangles.begin(), w.mesh.triangles.end(), all.mesh.triangles.begin())) << k;
    if (k > 0) {
      EXPECT_GT(p.triangle_count(), previous_m) << k;
    }
    previous_m = p.triangle_count();
    // Robots do not change the world.
    if (k % 25 == 0) {
      const Problem fewer = make_random_polygons({k, 2, 3});
      EXPECT_TRUE(same_geometry(fewer.scene->obstacles, w)) << k;
    }
  }
  EXPECT_EQ(make_random_polygons({0, 8, 3}).triangle_count(), 8u * 16u);  // the robots alone
}

TEST(Scenarios, MGrowsWithCellsAndRobots) {
  for (int n = 1; n <= 5; ++n) EXPECT_EQ(make_grid3d({n, 0.05, 1}).triangle_count(), 12u * n * n * n + 24u) << n;
  const std::size_t world = make_cubicles({1}).scene->obstacles.mesh.triangle_count();
  for (int l = 1; l <= CubiclesParams::kMaxRobots; ++l) {
    const Problem p = make_cubicles({l});
    EXPECT_EQ(p.scene->obstacles.mesh.triangle_count(), world) << l;  // one office for every l
    EXPECT_EQ(p.triangle_count(), world + 24u * l) << l;
  }
}

TEST(Scenarios, ProblemLayout) {
  for (const char* spec : {"grid3d", "cubicles:robots=3", "random_polygons:robots=5", "hypercube:d=7"}) {
    const Problem p = make_scenario(spec);
    EXPECT_EQ(p.start.size(), static_cast<std::size_t>(p.state_size())) << spec;
    EXPECT_EQ(p.goal.size(), static_cast<std::size_t>(p.state_size())) << spec;
    ASSERT_EQ(p.lower.size(), p.upper.size()) << spec;
    if (p.scene) {
      EXPECT_EQ(p.lower.size(), p.scene->pose == PoseKind::kPlanar ? 2u : 3u) << spec;
      for (std::size_t i = 0; i < p.lower.size(); ++i) {
        EXPECT_EQ(p.lower[i], p.scene->bounds.min()[static_cast<int>(i)]) << spec;
        EXPECT_EQ(p.upper[i], p.scene->bounds.max()[static_cast<int>(i)]) << spec;
      }
    }
  }
}

// --- Export -----------------------------------------------------------------

struct Obj {
  std::vector<std::string> objects;
  std::size_t vertices = 0, faces = 0;
  bool indices_ok = true;
};

Obj parse_obj(const std::string& text) {
  Obj obj;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "o") {
      std::string name;
      ls >> name;
      obj.objects.push_back(name);
    } else if (tag == "v") {
      double x = NAN, y = NAN, z = NAN;
      ls >> x >> y >> z;
      obj.indices_ok = obj.indices_ok && std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
      ++obj.vertices;
    } else if (tag == "f") {
      std::string index;
      int count = 0;
      while (ls >> index) {
        const long i = std::stol(index.substr(0, index.find('/')));
        obj.indices_ok = obj.indices_ok && i >= 1 && static_cast<std::size_t>(i) <= obj.vertices;
        ++count;
      }
      obj.indices_ok = obj.indices_ok && count == 3;
      ++obj.faces;
    }
  }
  return obj;
}

TEST(Export, RigidScenesWriteEveryTriangle) {
  for (const char* spec : {"grid3d:cells=2", "cubicles:robots=3", "random_polygons:polygons=10,robots=4"}) {
    const Problem p = make_scenario(spec);
    std::ostringstream out;
    p.write_obj(out);
    const Obj obj = parse_obj(out.str());
    EXPECT_TRUE(obj.indices_ok) << spec;
    EXPECT_EQ(obj.faces, p.triangle_count()) << spec;
    std::vector<std::string> names{"world"};
    for (int r = 0; r < p.scene->robot_count(); ++r) names.push_back("robot" + std::to_string(r));
    EXPECT_EQ(obj.objects, names) << spec;
  }
}

TEST(Export, RobotsArePlacedAtTheStart) {
  const Problem p = make_scenario("cubicles:robots=1");
  std::ostringstream out;
  p.write_obj(out);
  // The robot's mesh, placed at the start, is the last object's vertices.
  const TriangleMesh placed = p.scene->placed_mesh(p.start.data());
  std::istringstream in(out.str());
  std::string line;
  std::vector<Vec3> vertices;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream ls(line.substr(2));
    Vec3 v;
    ls >> v.x() >> v.y() >> v.z();
    vertices.push_back(v);
  }
  ASSERT_EQ(vertices.size(), placed.vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) EXPECT_NEAR((vertices[i] - placed.vertices[i]).norm(), 0.0, 1e-12);
}

TEST(Export, HypercubeWritesItsFirstThreeAxes) {
  std::ostringstream d8, d2, none;
  make_scenario("hypercube:d=8,mu=0.25").write_obj(d8);
  make_scenario("hypercube:d=2").write_obj(d2);
  make_scenario("hypercube:d=3,mu=0").write_obj(none);
  EXPECT_EQ(parse_obj(d8.str()).faces, 12u);
  EXPECT_TRUE(parse_obj(d8.str()).indices_ok);
  EXPECT_NE(d8.str().find("first 3 axes"), std::string::npos);
  EXPECT_EQ(parse_obj(d2.str()).faces, 12u);
  EXPECT_EQ(parse_obj(none.str()).faces, 0u);
  EXPECT_NE(none.str().find("none"), std::string::npos);
}

}  // namespace
}  // namespace nncd
