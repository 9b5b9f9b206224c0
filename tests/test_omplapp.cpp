// OMPL.app problem files: the .cfg syntax as OMPL.app's readers accept it
// (CRLF, comments, extra sections, repeated planner entries), the 2D / 3D
// rule, an error naming the line for every bad input, and the data/ problems
// loaded as OMPL.app sets them up (robot centre, bounds, axis-angle start and
// goal) with known-answer poses on the FCL checker.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <unistd.h>

#include "nncd/collision/checker.hpp"
#include "nncd/core/error.hpp"
#include "nncd/core/rng.hpp"
#include "nncd/io/omplapp_cfg.hpp"
#include "nncd/scenario/omplapp_problem.hpp"
#include "nncd/scenario/scenario.hpp"
#include "nncd/scenario/sectioned_copies.hpp"
#include "peers/omplapp_fcl.hpp"

namespace nncd {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
const std::string kProblems = std::string(NNCD_DATA_DIR) + "/problems/";

OmplAppConfig parse(const std::string& text, const std::string& source = "t.cfg") {
  std::istringstream in(text);
  return parse_omplapp_cfg(in, source);
}

// The message of the InputError parse(text) throws.
std::string parse_error(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return "";
}

constexpr const char* kPose3d =
    "start.x = 1\nstart.y = 2\nstart.z = 3\nstart.theta = 0\nstart.axis.x = 1\nstart.axis.y = 0\nstart.axis.z = 0\n"
    "goal.x = 4\ngoal.y = 5\ngoal.z = 6\ngoal.theta = 0\ngoal.axis.x = 1\ngoal.axis.y = 0\ngoal.axis.z = 0\n";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// ---------------------------------------------------------------------------
// Parsing good files

TEST(OmplAppCfg, ParsesARealLookingFileWithCrlfCommentsAndExtraSections) {
  const std::string text =
      "\xEF\xBB\xBF# written on Windows\r\n"
      "[problem]\r\n"
      "name = Home\r\n"
      "  robot =   Home_robot.dae  \r\n"
      "world=Home_env.dae\r\n"
      "objective = length\r\n"
      "; make PRM act like an optimizing planner:\r\n"
      "objective.threshold = 0\r\n"
      "start.x = 252.95   # inline comment\r\n"
      "start.y = -214.95\r\n"
      "Start.Z = 46.19\r\n"
      "start.theta = 0\r\n"
      "start.axis.x = 1\r\n"
      "start.axis.y = 0\r\n"
      "start.axis.z = 0\r\n"
      "goal.x = 262.95\r\n"
      "goal.y = 75.05\r\n"
      "goal.z = 46.19\r\n"
      "goal.theta = 3.14159\r\n"
      "goal.axis.x = 0\r\n"
      "goal.axis.y = 0\r\n"
      "goal.axis.z = -1\r\n"
      "volume.min.x = -383.802642822\r\n"
      "volume.min.y = -371.469055176\r\n"
      "volume.min.z = -0.196851730347\r\n"
      "volume.max.x = 324.997131348\r\n"
      "volume.max.y = 337.893371582\r\n"
      "volume.max.z = 142.332290649\r\n"
      "longest_valid_segment_fraction = 0.01\r\n"
      "\r\n"
      "[benchmark]\r\n"
      "time_limit=60.0\r\n"
      "run_count=50\r\n"
      "\r\n"
      "[planner]\r\n"
      "prm=\r\n"
      "aps=\r\n"
      "aps.name=APS1\r\n"
      "aps=\r\n"
      "aps.name=APS4\r\n";
  const OmplAppConfig c = parse(text);
  EXPECT_EQ(c.dimension, 3);
  EXPECT_EQ(c.name, "Home");
  EXPECT_EQ(c.robot, "Home_robot.dae");
  EXPECT_EQ(c.world, "Home_env.dae");
  EXPECT_EQ(c.robot_line, 4);
  EXPECT_EQ(c.world_line, 5);
  EXPECT_EQ(c.problem_line, 2);
  EXPECT_EQ(c.start.position, Vec3(252.95, -214.95, 46.19));
  EXPECT_EQ(c.start.line, 9);
  EXPECT_EQ(c.goal.position, Vec3(262.95, 75.05, 46.19));
  EXPECT_DOUBLE_EQ(c.goal.theta, 3.14159);
  EXPECT_EQ(c.goal.axis, Vec3(0, 0, -1));
  ASSERT_TRUE(c.volume);
  EXPECT_EQ(c.volume->min, Vec3(-383.802642822, -371.469055176, -0.196851730347));
  EXPECT_EQ(c.volume->max, Vec3(324.997131348, 337.893371582, 142.332290649));

  // Everything is kept: unknown problem keys, other sections, repeated entries.
  const CfgSection* problem = c.section("PROBLEM");
  ASSERT_NE(problem, nullptr);
  ASSERT_NE(problem->find("objective"), nullptr);
  EXPECT_EQ(problem->find("objective")->value, "length");
  EXPECT_EQ(problem->find("longest_valid_segment_fraction")->value, "0.01");
  EXPECT_EQ(problem->find("start.z")->line, 11);  // keys are lower-cased
  const CfgSection* benchmark = c.section("benchmark");
  ASSERT_NE(benchmark, nullptr);
  EXPECT_EQ(benchmark->find("run_count")->value, "50");
  const CfgSection* planner = c.section("planner");
  ASSERT_NE(planner, nullptr);
  ASSERT_EQ(planner->entries.size(), 5u);
  EXPECT_EQ(planner->entries[1].key, "aps");
  EXPECT_EQ(planner->entries[1].value, "");
  EXPECT_EQ(planner->find("aps.name")->value, "APS4");  // the last one
  EXPECT_EQ(c.sections.size(), 3u);
}

TEST(OmplAppCfg, TwoDimensionalFormHasThetaOnly) {
  const OmplAppConfig c = parse(
      "[problem]\nrobot = r.dae\nworld = w.dae\nstart.x = 0.01\nstart.y = -0.15\nstart.theta = 0.0\n"
      "goal.x = 41.01\ngoal.y = -0.15\ngoal.theta = 0.802851455917\n"
      "volume.min.x = -55.0\nvolume.min.y = -55.0\nvolume.max.x = 55.0\nvolume.max.y = 55.0\n"
      "volume.min.z = 7\n");  // ignored in 2D, as OMPL.app ignores it
  EXPECT_EQ(c.dimension, 2);
  EXPECT_EQ(c.goal.position, Vec3(41.01, -0.15, 0));
  EXPECT_DOUBLE_EQ(c.goal.theta, 0.802851455917);
  EXPECT_EQ(c.goal.axis, Vec3::UnitZ());
  ASSERT_TRUE(c.volume);
  EXPECT_EQ(c.volume->min, Vec3(-55, -55, 0));
  EXPECT_EQ(c.volume->max, Vec3(55, 55, 0));
}

TEST(OmplAppCfg, VolumeIsOptionalAndNumbersMayCarryASign) {
  const OmplAppConfig c = parse("[problem]\nrobot=r\nworld=w\n" + replace(kPose3d, "start.x = 1", "start.x = +.5e1"));
  EXPECT_FALSE(c.volume);
  EXPECT_EQ(c.start.position.x(), 5.0);
}

TEST(OmplAppCfg, RotationIsOmplsAxisAngle) {
  OmplAppPose p;
  p.theta = kPi / 2;
  p.axis = Vec3(0, 0, 2);  // normalised first
  const Eigen::Quaterniond q = p.rotation();
  EXPECT_NEAR(q.x(), 0.0, 1e-15);
  EXPECT_NEAR(q.y(), 0.0, 1e-15);
  EXPECT_NEAR(q.z(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(q.w(), std::sqrt(0.5), 1e-15);
  p.axis = Vec3::Zero();
  EXPECT_TRUE(p.rotation().isApprox(Eigen::Quaterniond::Identity()));
  // A zero axis with theta 0 is accepted (the identity).
  std::string text = "[problem]\nrobot=r\nworld=w\n" + std::string(kPose3d);
  text.replace(text.find("start.axis.x = 1"), 16, "start.axis.x = 0");
  EXPECT_TRUE(parse(text).start.rotation().isApprox(Eigen::Quaterniond::Identity()));
}

// ---------------------------------------------------------------------------
// Every error names source:line and what was expected.

struct BadCfg {
  const char* what;
  std::string text;
  int line;
  const char* says;
};

std::string problem3d(const std::string& extra = "") {
  return "[problem]\nrobot = r.dae\nworld = w.dae\n" + std::string(kPose3d) + extra;
}

TEST(OmplAppCfg, EveryErrorNamesTheLine) {
  const std::string volume =
      "volume.min.x = -1\nvolume.min.y = -1\nvolume.min.z = -1\nvolume.max.x = 1\nvolume.max.y = 1\nvolume.max.z = 1\n";
  const BadCfg cases[] = {
      {"no '='", "[problem]\nrobot = r\nstart.x 3\n", 3, "expected 'key = value'"},
      {"open header", "# c\n[problem\n", 2, "expected ']'"},
      {"empty header", "[ ]\n", 1, "section name"},
      {"no key", "[problem]\n = 4\n", 2, "expected a key"},
      {"duplicate", problem3d("start.x = 5\n"), 18, "duplicate key 'start.x' in [problem] (first given on line 4)"},
      {"misspelt", problem3d("start.q = 1\n"), 18, "unknown key 'start.q'"},
      {"misspelt volume", problem3d("volume.mni.x = 1\n"), 18, "unknown key 'volume.mni.x'"},
      {"not a number", replace(problem3d(), "goal.y = 5", "goal.y = five"), 12,
       "expected a finite number for 'goal.y'"},
      {"trailing junk", replace(problem3d(), "goal.y = 5", "goal.y = 5m"), 12, "found '5m'"},
      {"empty number", replace(problem3d(), "goal.y = 5", "goal.y ="), 12, "expected a finite number"},
      {"nan", replace(problem3d(), "start.z = 3", "start.z = nan"), 6, "expected a finite number"},
      {"inf", replace(problem3d(), "start.z = 3", "start.z = -inf"), 6, "expected a finite number"},
      {"overflow", replace(problem3d(), "start.z = 3", "start.z = 1e999"), 6, "expected a finite number"},
      {"no problem", "[benchmark]\nrun_count = 3\n\n", 3, "expected a [problem] section"},
      {"no robot", "\n[problem]\nworld = w\n" + std::string(kPose3d), 2, "no 'robot' key"},
      {"empty robot", "[problem]\nrobot =  # nothing\nworld = w\n" + std::string(kPose3d), 2,
       "expected a mesh file name"},
      {"no world", "[problem]\nrobot = r\n" + std::string(kPose3d), 1, "no 'world' key"},
      {"3D missing axis", replace(problem3d(), "goal.axis.y = 0\n", ""), 1,
       "no 'goal.axis.y' key; the problem is 3D ('start.z' is given on line 6)"},
      {"2D missing theta", "[problem]\nrobot=r\nworld=w\nstart.x=0\nstart.y=0\nstart.theta=0\ngoal.x=1\ngoal.y=1\n", 1,
       "no 'goal.theta' key"},
      {"volume incomplete", problem3d(replace(volume, "volume.max.z = 1\n", "")), 18,
       "incomplete volume: 'volume.max.z' is missing"},
      {"volume empty", problem3d(replace(volume, "volume.min.y = -1", "volume.min.y = 1")), 19,
       "volume.min.y = 1 is not below volume.max.y = 1"},
      {"zero axis",
       replace(replace(problem3d(), "start.axis.x = 1", "start.axis.x = 0"), "start.theta = 0", "start.theta = 1.5"), 8,
       "start.axis is (0, 0, 0): a rotation of start.theta = 1.5 needs a nonzero axis"},
  };
  for (const BadCfg& c : cases) {
    const std::string what = parse_error(c.text);
    const std::string prefix = "t.cfg:" + std::to_string(c.line) + ": ";
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << c.what << ": " << what;
    EXPECT_NE(what.find(c.says), std::string::npos) << c.what << ": " << what;
  }
}

TEST(OmplAppCfg, MissingFile) {
  EXPECT_THROW(parse_omplapp_cfg_file("/nonexistent/x.cfg"), InputError);
  try {
    load_omplapp_problem("/nonexistent/x.cfg");
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/x.cfg: ", 0), 0u) << e.what();
  }
}

// ---------------------------------------------------------------------------
// The data/ problems, set up as OMPL.app sets them up

class OmplAppProblem : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("nncd_test_omplapp_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(dir_ / name, std::ios::binary) << content;
    return (dir_ / name).string();
  }

  fs::path dir_;
};

void expect_near(const std::vector<double>& got, const std::vector<double>& want, double tol = 1e-12) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], tol) << "index " << i;
}

// Answers of the FCL checker, with and without its clearance field.
std::vector<bool> answers(const Problem& p, const std::vector<std::vector<double>>& poses) {
  std::vector<bool> out;
  for (ClearanceFieldMode field : {ClearanceFieldMode::kOn, ClearanceFieldMode::kOff}) {
    CheckerOptions options;
    options.clearance_field = field;
    auto checker = p.make_checker("fcl", options);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const bool valid = checker->valid(poses[i].data());
      if (field == ClearanceFieldMode::kOn)
        out.push_back(valid);
      else
        EXPECT_EQ(valid, out[i]) << "pose " << i << ": the clearance field changed the answer";
    }
  }
  return out;
}

std::vector<double> se3(double x, double y, double z, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return {x, y, z, q.x(), q.y(), q.z(), q.w()};
}
Eigen::Quaterniond about(const Vec3& axis, double angle) { return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)); }

// tests/data/omplapp/3D/cubicles.cfg, the study's --omplapp fixture, is
// nncd's cubicles:robots=1,scale=25 as OMPL.app files: its robot centred on
// its vertex mean, so the same poses, moved by that offset, get the same
// answers (and its start and goal are the scenario's).
TEST_F(OmplAppProblem, TheStudysOmplAppFixtureIsTheCubiclesScenario) {
  const Problem file = load_omplapp_problem(std::string(NNCD_TEST_DATA_DIR) + "/omplapp/3D/cubicles.cfg");
  const Problem scenario = make_scenario("cubicles:robots=1,scale=25");
  EXPECT_EQ(file.triangle_count(), scenario.triangle_count());
  EXPECT_EQ(file.lower, scenario.lower);
  EXPECT_EQ(file.upper, scenario.upper);
  const Vec3 offset =
      Vec3(file.start[0], file.start[1], file.start[2]) - Vec3(scenario.start[0], scenario.start[1], scenario.start[2]);
  const auto moved = [&](const std::vector<double>& q) {
    const Eigen::Quaterniond r(q[6], q[3], q[4], q[5]);
    const Vec3 t = Vec3(q[0], q[1], q[2]) + r * offset;
    return std::vector<double>{t.x(), t.y(), t.z(), q[3], q[4], q[5], q[6]};
  };
  for (std::size_t k = 0; k < 7; ++k) EXPECT_NEAR(moved(scenario.goal)[k], file.goal[k], 1e-9) << k;
  Rng rng(21);
  std::vector<std::vector<double>> poses, moved_poses;
  for (int i = 0; i < 400; ++i) {
    std::vector<double> q(7);
    for (std::size_t k = 0; k < 3; ++k) q[k] = rng.uniform(scenario.lower[k], scenario.upper[k]);
    double n = 0.0;
    for (std::size_t k = 3; k < 7; ++k) n += (q[k] = rng.normal()) * q[k];
    for (std::size_t k = 3; k < 7; ++k) q[k] /= std::sqrt(n);
    // The reference points differ (frame origin, vertex mean), so do the
    // bounds tests: poses whose moved point leaves the box are not compared.
    const std::vector<double> m = moved(q);
    bool inside = true;
    for (std::size_t k = 0; k < 3; ++k) inside = inside && m[k] >= file.lower[k] && m[k] <= file.upper[k];
    if (!inside) continue;
    poses.push_back(q);
    moved_poses.push_back(m);
  }
  ASSERT_GT(poses.size(), 300u);
  const std::vector<bool> a = answers(scenario, poses), b = answers(file, moved_poses);
  int valid = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]) << "pose " << i;
    valid += a[i];
  }
  EXPECT_GT(valid, 40);
  EXPECT_LT(valid, static_cast<int>(poses.size()) - 40);
}

// --copies: l copies of a file's robot, each in its own section of its box
// (the grid tiles it), starts and goals free for the whole problem (robots
// and world) and far apart, the same for the same seed.
TEST_F(OmplAppProblem, SectionedCopiesTileTheBoxWithFreeStartsAndGoals) {
  for (const std::string& cfg : {std::string(NNCD_TEST_DATA_DIR) + "/omplapp/3D/cubicles.cfg",
                                 kProblems + "wall_hole.cfg", kProblems + "maze_planar.cfg"}) {
    SCOPED_TRACE(cfg);
    const Problem one = load_omplapp_problem(cfg);
    const std::size_t axes = one.lower.size();
    for (const int l : {1, 2, 3, 6}) {
      SCOPED_TRACE(l);
      const Problem p = sectioned_copies(one, {l, 7});
      ASSERT_TRUE(p.scene);
      ASSERT_EQ(p.scene->robot_count(), l);
      ASSERT_EQ(p.robot_bounds.size(), static_cast<std::size_t>(l));
      EXPECT_EQ(p.space(), l == 1 ? one.space() : one.space() + "^" + std::to_string(l));
      double volume = 0.0, box = 1.0;
      for (std::size_t k = 0; k < axes; ++k) box *= one.upper[k] - one.lower[k];
      for (int i = 0; i < l; ++i) {
        const Problem::Box& b = p.robot_bounds[static_cast<std::size_t>(i)];
        double v = 1.0;
        for (std::size_t k = 0; k < axes; ++k) {
          EXPECT_GE(b.lower[k], one.lower[k]);
          EXPECT_LE(b.upper[k], one.upper[k]);
          v *= b.upper[k] - b.lower[k];
          const std::size_t at = static_cast<std::size_t>(i * p.scene->pose_size()) + k;
          EXPECT_GE(p.start[at], b.lower[k]);
          EXPECT_LE(p.start[at], b.upper[k]);
          EXPECT_GE(p.goal[at], b.lower[k]);
          EXPECT_LE(p.goal[at], b.upper[k]);
        }
        volume += v;
        for (int j = 0; j < i; ++j) {
          const Problem::Box& o = p.robot_bounds[static_cast<std::size_t>(j)];
          bool apart = false;
          for (std::size_t k = 0; k < axes; ++k) apart = apart || b.lower[k] >= o.upper[k] || o.lower[k] >= b.upper[k];
          EXPECT_TRUE(apart) << i << " " << j;
        }
      }
      EXPECT_NEAR(volume, box, 1e-9 * box);
      const auto checker = p.make_checker();
      EXPECT_TRUE(checker->valid(p.start.data()));
      EXPECT_TRUE(checker->valid(p.goal.data()));
      if (l == 1) {
        EXPECT_EQ(p.start, one.start);
        EXPECT_EQ(p.goal, one.goal);
      } else {
        EXPECT_EQ(sectioned_copies(one, {l, 7}).start, p.start);
        EXPECT_NE(sectioned_copies(one, {l, 8}).start, p.start);
      }
    }
  }
  const Problem one = load_omplapp_problem(kProblems + "wall_hole.cfg");
  EXPECT_THROW(sectioned_copies(one, {0, 1}), InputError);
  EXPECT_THROW(sectioned_copies(one, {SectionedCopies::kMaxCopies + 1, 1}), InputError);
  EXPECT_THROW(sectioned_copies(make_scenario("cubicles:robots=2"), {2, 1}), InputError);
  // Sections narrower than the robot: a 2-unit cube in a 3-unit box, cut in four.
  Problem small = one;
  small.lower = {0, 0, 0};
  small.upper = {3, 3, 3};
  small.scene->bounds = Eigen::AlignedBox3d(Vec3::Zero(), Vec3(3, 3, 3));
  small.scene->robots[0] = Geometry();
  small.scene->robots[0].add_box(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  try {
    sectioned_copies(small, {4, 1});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("narrower than the robot"), std::string::npos) << e.what();
  }
}

TEST_F(OmplAppProblem, WallHole) {
  const Problem p = load_omplapp_problem(kProblems + "wall_hole.cfg");
  EXPECT_EQ(p.name, kProblems + "wall_hole.cfg");
  EXPECT_EQ(p.space(), "SE3");
  ASSERT_TRUE(p.scene);
  EXPECT_EQ(p.scene->pose, PoseKind::kSpatial);
  ASSERT_EQ(p.scene->robot_count(), 1);
  expect_near(p.lower, {-6, -6, -6});
  expect_near(p.upper, {6, 6, 6});
  expect_near(p.start, {-3, -3, 0, 0, 0, 0, 1});
  expect_near(p.goal, {3, -3, 0, 0, 0, std::sqrt(0.5), std::sqrt(0.5)});
  EXPECT_EQ(p.triangle_count(), 48u + 12u);
  // The cube [2,3] x [3,4] x [4,5] centred on its vertex mean.
  const TriangleMesh& robot = p.scene->robots[0].mesh;
  EXPECT_TRUE(robot.vertex_average().isZero(1e-12));
  EXPECT_TRUE(robot.bounding_box().min().isApprox(Vec3(-0.5, -0.5, -0.5)));
  EXPECT_TRUE(robot.bounding_box().max().isApprox(Vec3(0.5, 0.5, 0.5)));

  const std::vector<std::vector<double>> poses = {
      p.start,
      p.goal,
      se3(0, -3, 0),                                  // the straight line's midpoint: in the wall
      se3(0, 0, 0),                                   // in the hole
      se3(0, 1.2, 0),                                 // across the hole's +y edge
      se3(0, 0, 0, about(Vec3::UnitX(), kPi / 4)),    // turned in the hole: half diagonal 0.71 < 1.5
      se3(0, 0, 1.2, about(Vec3::UnitX(), kPi / 4)),  // turned, its corner through the hole's top
      se3(-3, -3, 0, about(Vec3(1, 1, 1).normalized(), 1.0)),
      se3(7, 0, 0),  // out of bounds
  };
  EXPECT_EQ(answers(p, poses), (std::vector<bool>{true, true, false, true, false, true, false, true, false}));
}

TEST_F(OmplAppProblem, LSlotInfersItsBounds) {
  const Problem p = load_omplapp_problem(kProblems + "l_slot.cfg");
  EXPECT_EQ(p.space(), "SE3");
  // No volume: the world's vertex box x [-0.25, 0.25], y [-5, 5], z [-2, 2],
  // grown to hold start (-3, 0, 0) and goal (3, 0, 0).
  expect_near(p.lower, {-3, -5, -2}, 1e-6);
  expect_near(p.upper, {3, 5, 2}, 1e-6);
  expect_near(p.goal, {3, 0, 0, std::sqrt(0.5), 0, 0, std::sqrt(0.5)});
  // The L centred on the mean of its 12 corners, (4/3, 1, 1/2).
  const TriangleMesh& robot = p.scene->robots[0].mesh;
  EXPECT_TRUE(robot.vertex_average().isZero(1e-6));
  EXPECT_TRUE(robot.bounding_box().min().isApprox(Vec3(-4.0 / 3, -1, -0.5), 1e-6));
  EXPECT_TRUE(robot.bounding_box().max().isApprox(Vec3(5.0 / 3, 1, 0.5), 1e-6));

  const Eigen::Quaterniond quarter = about(Vec3::UnitX(), kPi / 2);
  const std::vector<std::vector<double>> poses = {
      p.start,
      p.goal,
      se3(0, 0, 0, about(Vec3::UnitX(), kPi / 4)),  // the straight line's midpoint: 45 degrees, too wide
      se3(0, 0, 0),                                 // not turned: the foot hits the -y wall
      se3(0, 0, 0, quarter),                        // turned: |y| <= 0.5 < 0.6, passes
      se3(0, 0.2, 0, quarter),                      // turned but off centre: y up to 0.7
      se3(-2, 0, 0),                                // not turned, its tip 0.08 short of the wall
      se3(-1.8, 0, 0),                              // ... and 0.12 into it
      se3(3.5, 0, 0),                               // out of the inferred bounds
  };
  EXPECT_EQ(answers(p, poses), (std::vector<bool>{true, true, false, false, true, false, true, false, false}));
}

TEST_F(OmplAppProblem, MazePlanar) {
  const Problem p = load_omplapp_problem(kProblems + "maze_planar.cfg");
  EXPECT_EQ(p.space(), "SE2");
  EXPECT_EQ(p.scene->pose, PoseKind::kPlanar);
  EXPECT_EQ(p.state_size(), 3);
  expect_near(p.lower, {0, 0});
  expect_near(p.upper, {10, 10});
  expect_near(p.start, {1.5, 1.5, 0});
  expect_near(p.goal, {8.5, 8.5, kPi / 2});
  EXPECT_EQ(p.triangle_count(), 72u + 12u);
  // In 2D OMPL.app centres x and y only: the robot keeps z in [0, 0.2].
  const Eigen::AlignedBox3d box = p.scene->robots[0].mesh.bounding_box();
  EXPECT_TRUE(box.min().isApprox(Vec3(-0.5, -0.2, 0), 1e-6)) << box.min().transpose();
  EXPECT_TRUE(box.max().isApprox(Vec3(0.5, 0.2, 0.2), 1e-6)) << box.max().transpose();

  const std::vector<std::vector<double>> poses = {
      p.start,
      p.goal,
      {5, 5, 0},            // the straight line's midpoint... is free: between the inner walls
      {3.4, 3.4, kPi / 4},  // the straight line crosses inner_1 here
      {3.4, 1.5, 0},        // across inner_1
      {3.4, 8.5, 0},        // above inner_1's end
      {3.4, 7.1, kPi / 2},  // turned, its end over inner_1's top y = 7
      {5, 5, 0.7},
      {0.3, 5, 0},   // into the west wall
      {10.5, 5, 0},  // out of bounds
  };
  EXPECT_EQ(answers(p, poses), (std::vector<bool>{true, true, true, false, false, true, false, true, false, false}));
}

TEST_F(OmplAppProblem, AnswersMatchFclCalledTheOmplAppWayOnRandomPoses) {
  for (const char* name : {"wall_hole.cfg", "l_slot.cfg", "maze_planar.cfg"}) {
    const Problem p = load_omplapp_problem(kProblems + name);
    auto ours = p.make_checker("fcl");
    peers::OmplAppFclChecker peer(*p.scene);
    Rng rng(7);
    const bool planar = p.scene->pose == PoseKind::kPlanar;
    int invalid = 0;
    const int n = 3000;
    for (int i = 0; i < n; ++i) {
      std::vector<double> q;
      // A little beyond the bounds on each side, so that the bounds test is exercised too.
      for (std::size_t k = 0; k < p.lower.size(); ++k) {
        const double pad = 0.05 * (p.upper[k] - p.lower[k]);
        q.push_back(rng.uniform(p.lower[k] - pad, p.upper[k] + pad));
      }
      if (planar) {
        q.push_back(rng.uniform(-kPi, kPi));
      } else {  // a uniform rotation (Shoemake)
        const double u1 = rng.uniform01(), u2 = rng.uniform(0, 2 * kPi), u3 = rng.uniform(0, 2 * kPi);
        q.insert(q.end(), {std::sqrt(1 - u1) * std::sin(u2), std::sqrt(1 - u1) * std::cos(u2),
                           std::sqrt(u1) * std::sin(u3), std::sqrt(u1) * std::cos(u3)});
      }
      const bool a = ours->valid(q.data());
      ASSERT_EQ(a, peer.valid(q.data())) << name << " pose " << i;
      invalid += !a;
    }
    // Both answers occur often enough to mean something.
    EXPECT_GT(invalid, n / 20) << name;
    EXPECT_LT(invalid, n - n / 20) << name;
  }
}

TEST_F(OmplAppProblem, BoundsGrowToHoldStartAndGoalAsInferProblemDefinitionBounds) {
  const fs::path meshes = fs::path(NNCD_DATA_DIR) / "meshes";
  const std::string cfg = write("grow.cfg", "[problem]\nrobot = " + (meshes / "box_robot.obj").string() +
                                                "\nworld = " + (meshes / "wall_hole.ply").string() + "\n" +
                                                replace(kPose3d, "start.x = 1", "start.x = -9") +
                                                "volume.min.x = -1\nvolume.min.y = -1\nvolume.min.z = -1\n"
                                                "volume.max.x = 1\nvolume.max.y = 1\nvolume.max.z = 1\n");
  const Problem p = load_omplapp_problem(cfg);
  expect_near(p.lower, {-9, -1, -1});
  expect_near(p.upper, {4, 5, 6});
}

TEST_F(OmplAppProblem, ThetaIsWrappedIn2D) {
  const fs::path meshes = fs::path(NNCD_DATA_DIR) / "meshes";
  write("car.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string cfg =
      write("wrap.cfg", "[problem]\nrobot = car.obj\nworld = " + (meshes / "planar_maze.obj").string() +
                            "\nstart.x=1\nstart.y=1\nstart.theta=4\ngoal.x=2\ngoal.y=2\n"
                            "goal.theta=-3.5\n");
  const Problem p = load_omplapp_problem(cfg);  // car.obj found next to the .cfg, not in the cwd
  EXPECT_NEAR(p.start[2], 4 - 2 * kPi, 1e-12);
  EXPECT_NEAR(p.goal[2], -3.5 + 2 * kPi, 1e-12);
  // No volume: the maze's box in x and y.
  expect_near(p.lower, {0, 0});
  expect_near(p.upper, {10, 10});
}

TEST_F(OmplAppProblem, MeshErrorsNameTheCfgLineAndTheMesh) {
  write("flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");  // no faces
  write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  struct Case {
    std::string text;
    std::string says;
  };
  const Case cases[] = {
      {"[problem]\nrobot = missing.obj\nworld = tri.obj\n" + std::string(kPose3d),
       "bad.cfg:2: robot mesh 'missing.obj': " + (dir_ / "missing.obj").string() + ": cannot open"},
      {"[problem]\nrobot = tri.obj\n\nworld = flat.obj\n" + std::string(kPose3d),
       "bad.cfg:4: world mesh 'flat.obj': " + (dir_ / "flat.obj").string() + ": the mesh file has no triangles"},
      // A world flat in z, with start and goal at z = 0 and no volume: no extent along z.
      {"[problem]\nrobot = tri.obj\nworld = tri.obj\n" +
           replace(replace(kPose3d, "start.z = 3", "start.z = 0"), "goal.z = 6", "goal.z = 0"),
       "bad.cfg:1: the bounds inferred from the world, the start and the goal have no extent along z"},
  };
  for (const Case& c : cases) {
    const std::string cfg = write("bad.cfg", c.text);
    try {
      load_omplapp_problem(cfg);
      ADD_FAILURE() << "no InputError: " << c.says;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(cfg + ":", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace nncd
