// The nncd command-line tool, run in-process: JSON as documented, values
// equal to the library's, and one-line errors with exit code 2.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include <unistd.h>

#include "cli.hpp"
#include "nncd/core/format.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/scenario/problem_inflation.hpp"
#include "nncd/scenario/scenario.hpp"
#include "nncd/space/spec.hpp"
#include "nncd/volume/ball_volume.hpp"
#include "nncd/volume/radius.hpp"
#include "planner_fixtures.hpp"

namespace nncd {
namespace {

struct CliResult {
  int code;
  std::string out, err;
};

CliResult run(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = cli::run(args, out, err);
  return {code, out.str(), err.str()};
}

TEST(CliRadius, PrintsTheDocumentedJson) {
  const CliResult r = run({"radius", "--space", "SE3:1,0.5", "--n", "5000", "--eta", "1.5", "--r", "0.3"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto json = nlohmann::json::parse(r.out);
  const std::vector<Atom> atoms = parse_space_spec("SE3:1,0.5").atoms();
  const ConnectionRadius expected = connection_radius(atoms, 5000, 1.5);
  EXPECT_EQ(json["space"], "SE3:1,0.5");
  EXPECT_EQ(json["dimension"], 6);
  EXPECT_DOUBLE_EQ(json["unit_ball_volume"].get<double>(), unit_ball_volume(atoms));
  EXPECT_DOUBLE_EQ(json["measure"].get<double>(), 9.869604401089358);
  EXPECT_DOUBLE_EQ(json["r_n"].get<double>(), expected.r_n);
  EXPECT_EQ(json["k_n"], k_n(6, 5000));
  EXPECT_DOUBLE_EQ(json["ball_volume"].get<double>(), ball_volume(atoms, 0.3));
  EXPECT_EQ(json.contains("heuristic_r_n"), expected.heuristic_applies);
  if (expected.heuristic_applies) {
    EXPECT_DOUBLE_EQ(json["heuristic_r_n"].get<double>(), expected.heuristic_r_n);
    EXPECT_EQ(json["effective_space"], expected.effective_space);
  }
}

TEST(CliRadius, NoHeuristicKeysWhenNoFactorSaturates) {
  const CliResult r = run({"radius", "--space", "SE3", "--n", "100000"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_LT(json["r_n"].get<double>(), 3.14159 / 2);
  EXPECT_FALSE(json.contains("heuristic_r_n"));
  EXPECT_FALSE(json.contains("effective_space"));
}

TEST(CliRadius, ReportsTheHeuristicWhenItApplies) {
  const CliResult r = run({"radius", "--space", "SE3^2", "--n", "1000"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  ASSERT_TRUE(json.contains("heuristic_r_n"));
  EXPECT_EQ(json["effective_space"], "R3:1^2");
  EXPECT_LT(json["heuristic_r_n"].get<double>(), json["r_n"].get<double>());
  EXPECT_FALSE(json.contains("ball_volume"));
}

TEST(CliRadius, FreeMeasureOverridesTheMeasure) {
  const CliResult full = run({"radius", "--space", "R4", "--n", "1000"});
  const CliResult half = run({"radius", "--space", "R4", "--n", "1000", "--free-measure", "0.5"});
  ASSERT_EQ(half.code, 0) << half.err;
  const auto a = nlohmann::json::parse(full.out), b = nlohmann::json::parse(half.out);
  EXPECT_DOUBLE_EQ(b["measure"].get<double>(), 0.5);
  EXPECT_NEAR(b["r_n"].get<double>(), a["r_n"].get<double>() * std::pow(0.5, 0.25), 1e-12);
}

TEST(CliRadius, BadArgumentsExitTwoWithOneLine) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"radius", "--n", "100"}, "--space"},
      {{"radius", "--space", "SE3"}, "--n"},
      {{"radius", "--space", "SE3", "--n", "1"}, "--n"},
      {{"radius", "--space", "SE3", "--n", "abc"}, "--n"},
      {{"radius", "--space", "SE3", "--n", "100", "--eta", "-1"}, "--eta"},
      {{"radius", "--space", "SE3", "--n", "100", "--eta", "nan"}, "--eta"},
      {{"radius", "--space", "SE3", "--n", "100", "--free-measure", "0"}, "--free-measure"},
      {{"radius", "--space", "SE3", "--n", "100", "--r", "-1"}, "--r"},
      {{"radius", "--space", "SE3", "--n", "100", "--r", "x"}, "--r"},
      {{"radius", "--space", "SE3:1,x", "--n", "100"}, "position 7"},
      {{"radius", "--space", "SE3", "--n", "100", "--bogus"}, "--bogus"},
      {{"nonsense"}, "nonsense"},
      {{}, "subcommand"},
  };
  for (const auto& [args, needle] : cases) {
    const CliResult r = run(args);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(r.code, 2) << joined;
    EXPECT_EQ(r.out, "") << joined;
    EXPECT_NE(r.err.find(needle), std::string::npos) << joined << "-> " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << joined << "-> " << r.err;
  }
}

TEST(CliRadius, HelpExitsZero) {
  const CliResult r = run({"radius", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--space"), std::string::npos);
}

}  // namespace
}  // namespace nncd

namespace nncd {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(CliNn, EveryBackendGivesTheSameAnswer) {
  // Angles across the seam, a duplicate state, a comment and a blank line.
  const std::string data =
      write_temp("nn_se2.csv", "# x, y, theta\n0,0,3.1\n0,0,-3.1\n\n1,1,0\n0.1,0,0  # near the origin\n0,0,3.1\n");
  std::string reference;
  for (const char* backend : {"linear", "kd_tree", "gnat", "cgal_kd"}) {
    const CliResult r =
        run({"nn", "--space", "SE2", "--backend", backend, "--data", data, "--k", "2", "--format", "json"});
    ASSERT_EQ(r.code, 0) << backend << ": " << r.err;
    if (reference.empty()) reference = r.out;
    EXPECT_EQ(r.out, reference) << backend;
  }
  // Query 0 excludes itself; its duplicate (id 4) is at distance 0.
  const auto first = nlohmann::json::parse(reference.substr(0, reference.find('\n')));
  EXPECT_EQ(first["query"], 0);
  EXPECT_EQ(first["ids"], nlohmann::json::parse("[4, 1]"));
  EXPECT_DOUBLE_EQ(first["dist"][1].get<double>(), 0.5 * (2 * std::numbers::pi - 6.2));
}

TEST(CliNn, CsvOutputAndSeparateQueries) {
  const std::string data = write_temp("nn_r2.csv", "0,0\n1,0\n0,2\n");
  const std::string queries = write_temp("nn_r2_q.csv", "0.9,0\n");
  const CliResult r = run({"nn", "--space", "R2", "--data", data, "--queries", queries, "--r", "1.5"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "query,rank,id,dist\n0,0,1,0.09999999999999998\n0,1,0,0.9\n");
}

TEST(CliNn, AllPairs) {
  const std::string data = write_temp("nn_ap.csv", "0,0\n1,0\n0,2\n0,0\n");
  for (const char* backend : {"linear", "kd_tree", "random_grid"}) {
    const CliResult r = run({"nn", "--space", "R2", "--backend", backend, "--data", data, "--all-pairs", "1"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "i,j,dist\n0,1,1\n0,3,0\n1,3,1\n") << backend;
  }
  const CliResult json = run({"nn", "--space", "R2", "--data", data, "--all-pairs", "0", "--format", "json"});
  EXPECT_EQ(json.out, "{\"i\":0,\"j\":3,\"dist\":0}\n");
}

TEST(CliNn, BadInputNamesTheFileAndLine) {
  const std::string arity = write_temp("bad_arity.csv", "0,0,0\n1,2\n");
  const std::string nan = write_temp("bad_nan.csv", "# ok\n0,0,nan\n");
  const std::string text = write_temp("bad_text.csv", "0,0,zero\n");
  const std::string trailing = write_temp("bad_trailing.csv", "0,0,0,\n");
  const std::string quat = write_temp("bad_quat.csv", "0,0,0,1\n0,0,0,1.01\n");
  const std::string good = write_temp("good.csv", "0,0,0\n");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"nn", "--space", "SE2", "--data", arity, "--nearest"},
       "bad_arity.csv:2: expected 3 numbers per state, found 2"},
      {{"nn", "--space", "SE2", "--data", nan, "--nearest"}, "bad_nan.csv:2: expected a finite number"},
      {{"nn", "--space", "SE2", "--data", text, "--nearest"}, "bad_text.csv:1: expected a finite number as value 3"},
      {{"nn", "--space", "SE2", "--data", trailing, "--nearest"}, "bad_trailing.csv:1:"},
      {{"nn", "--space", "SO3", "--data", quat, "--nearest"}, "bad_quat.csv:2: the quaternion"},
      {{"nn", "--space", "SE2", "--data", "/no/such/file.csv", "--nearest"}, "/no/such/file.csv: cannot open"},
      {{"nn", "--space", "SE2", "--data", good, "--k", "1", "--r", "1"}, "exactly one of"},
      {{"nn", "--space", "SE2", "--data", good}, "exactly one of"},
      {{"nn", "--space", "SE2", "--data", good, "--k", "-1"}, "--k"},
      {{"nn", "--space", "SE2", "--data", good, "--nearest", "--backend", "quad"}, "unknown NN backend 'quad'"},
      {{"nn", "--space", "SE2", "--data", good, "--nearest", "--backend", "random_grid"},
       "--backend random_grid does not answer nearest queries"},
      {{"nn", "--space", "SE2", "--data", good, "--r", "0", "--backend", "random_grid"},
       "random_grid is built for one radius: it needs --r or --all-pairs > 0"},
      {{"nn", "--space", "SE2", "--data", good, "--nearest", "--backend", "kd_tree", "--nn-option", "leaf_size=0"},
       "kd_tree: option leaf_size=0: expected integer in [1, 1048576]"},
      {{"nn", "--space", "SE2", "--data", good, "--nearest", "--backend", "kd_tree", "--nn-option", "leaf_size=2.5"},
       "kd_tree: option leaf_size=2.5: expected integer"},
      {{"nn", "--space", "SE2", "--data", good, "--nearest", "--backend", "kd_tree", "--nn-option", "depth=3"},
       "kd_tree: unknown option 'depth' (expected one of: leaf_size, bounds)"},
      {{"nn", "--space", "SE2", "--data", good, "--nearest", "--nn-option", "leaf_size"},
       "--nn-option: expected key=value, got 'leaf_size'"},
      {{"nn", "--space", "SE2", "--data", good, "--nearest", "--backend", "linear", "--nn-option", "leaf_size=4"},
       "linear: unknown option 'leaf_size' (it takes none)"},
      {{"nn", "--space", "SE2", "--data", good, "--nearest", "--backend", "gnat", "--nn-option", "rebalancing=yes"},
       "gnat: option rebalancing=yes: expected one of: on, off"},
      {{"nn", "--space", "SE2", "--data", good, "--nearest", "--format", "xml"}, "--format"},
      {{"nn", "--space", "SE9", "--data", good, "--nearest"}, "position 1"},
  };
  for (const auto& [args, needle] : cases) {
    const CliResult r = run(args);
    EXPECT_EQ(r.code, 2) << needle;
    EXPECT_NE(r.err.find(needle), std::string::npos) << needle << " -> " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
}  // namespace nncd

namespace nncd {
namespace {

std::string data_file(const std::string& relative) { return std::string(NNCD_DATA_DIR) + "/" + relative; }

TEST(CliCollide, PrintsOneLinePerPose) {
  // The centred square [0.25, 0.75]^2 (measure 0.25), closed; [0, 1]^2 bounds.
  const std::string poses = write_temp("hc_poses.csv", "0.5,0.5\n0.1,0.1\n0.75,0.5\n0.7500001,0.5\n1.5,0.5\n");
  const CliResult r = run({"collide", "--scenario", "hypercube:d=2,mu=0.25", "--poses", poses});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "0\n1\n0\n1\n0\n");
  const CliResult fat = run({"collide", "--scenario", "hypercube:d=2,mu=0.25", "--poses", poses, "--margin", "0.01"});
  EXPECT_EQ(fat.out, "0\n1\n0\n0\n0\n");
  // --margin is a shorthand of the checker's option.
  const CliResult option =
      run({"collide", "--scenario", "hypercube:d=2,mu=0.25", "--poses", poses, "--checker-option", "margin=0.01"});
  ASSERT_EQ(option.code, 0) << option.err;
  EXPECT_EQ(option.out, fat.out);
}

TEST(CliCollide, OmplAppProblemStartAndGoalAreFreeAndTheWallIsNot) {
  // wall_hole.cfg: the start (-3, -3, 0) and goal (3, -3, 0, a quarter turn
  // about z) are free; a robot at the origin of the wall (x = 0) is not,
  // unless it is in the hole (y = z = 0).
  const std::string poses = write_temp("wall_poses.csv",
                                       "-3,-3,0, 0,0,0,1\n"
                                       "3,-3,0, 0,0,0.7071067811865476,0.7071067811865476\n"
                                       "0,-3,0, 0,0,0,1\n"
                                       "0,0,0, 0,0,0,1\n");
  for (const char* checker : {"fcl"}) {
    const CliResult r =
        run({"collide", "--problem", data_file("problems/wall_hole.cfg"), "--poses", poses, "--checker", checker});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "1\n1\n0\n1\n") << checker;
  }
}

TEST(CliCollide, EveryCheckerOfAScenarioAgreesOnItsStartAndGoal) {
  for (const char* spec : {"grid3d:cells=3", "cubicles:robots=2"}) {
    const Problem problem = make_scenario(spec);
    std::ostringstream csv;
    for (const auto* state : {&problem.start, &problem.goal}) {
      for (std::size_t i = 0; i < state->size(); ++i) csv << (i ? "," : "") << format_number((*state)[i]);
      csv << '\n';
    }
    const std::string poses = write_temp("scenario_poses.csv", csv.str());
    for (const char* checker : {"fcl", "box", "ccd_gjk", "ccd_mpr"}) {
      const CliResult r = run({"collide", "--scenario", spec, "--poses", poses, "--checker", checker});
      ASSERT_EQ(r.code, 0) << spec << " " << checker << ": " << r.err;
      EXPECT_EQ(r.out, "1\n1\n") << spec << " " << checker;
    }
  }
}

TEST(CliCollide, BadInputExitsTwoNamingWhatIsWrong) {
  const std::string good = write_temp("good_se3.csv", "-3,-3,0,0,0,0,1\n");
  const std::string short_line = write_temp("short_se3.csv", "-3,-3,0,0,0,0,1\n1,2,3\n");
  const std::string cfg_no_mesh = write_temp("no_mesh.cfg",
                                             "[problem]\nrobot = missing_robot.obj\nworld = missing_world.obj\n"
                                             "start.x = 0\nstart.y = 0\nstart.theta = 0\n"
                                             "goal.x = 1\ngoal.y = 1\ngoal.theta = 0\n");
  const std::string cfg_bad = write_temp("bad.cfg", "[problem]\nrobot = a.obj\nstart.x = zero\n");
  const std::string wall = data_file("problems/wall_hole.cfg");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"collide", "--problem", wall, "--poses", short_line}, "short_se3.csv:2: expected 7 numbers per state"},
      {{"collide", "--problem", wall, "--poses", "/no/poses.csv"}, "/no/poses.csv: cannot open"},
      {{"collide", "--problem", cfg_no_mesh, "--poses", good}, "missing_robot.obj"},
      {{"collide", "--problem", cfg_bad, "--poses", good}, "bad.cfg:3"},
      {{"collide", "--problem", "/no/problem.cfg", "--poses", good}, "/no/problem.cfg"},
      {{"collide", "--scenario", "grid3d:cells=4,colour=red", "--poses", good}, "unknown key 'colour'"},
      {{"collide", "--scenario", "hypercube:d=0", "--poses", good}, "d=0"},
      {{"collide", "--scenario", "maze", "--poses", good}, "maze"},
      {{"collide", "--problem", wall, "--scenario", "grid3d", "--poses", good}, "exactly one of"},
      {{"collide", "--poses", good}, "exactly one of"},
      {{"collide", "--problem", wall, "--poses", good, "--checker", "gjk"}, "gjk"},
      {{"collide", "--problem", wall, "--poses", good, "--checker", "box"}, "box"},
      {{"collide", "--problem", wall, "--poses", good, "--bv", "sphere"}, "sphere"},
      {{"collide", "--problem", wall, "--poses", good, "--margin", "-1"}, "--margin: fcl: option margin=-1"},
      {{"collide", "--problem", wall, "--poses", good, "--checker-option", "bv=OBB", "--bv", "RSS"}, "not both"},
      {{"collide", "--problem", wall, "--poses", good, "--checker-option", "cells=4"},
       "--checker-option: fcl: unknown option 'cells' (expected one of: margin, bv, clearance_field, field_cells)"},
      {{"collide", "--problem", wall, "--poses", good, "--checker-option", "field_cells=5000"}, "field_cells=5000"},
      {{"collide", "--problem", wall, "--poses", good, "--checker-option", "margin"}, "expected key=value"},
      {{"collide", "--scenario", "hypercube:d=2", "--poses", good, "--bv", "OBB"},
       "--bv: hypercube: unknown option 'bv' (expected one of: margin)"},
      {{"collide", "--problem", wall, "--poses", good, "--checker", "nope", "--margin", "1"}, "unknown checker 'nope'"},
  };
  for (const auto& [args, needle] : cases) {
    const CliResult r = run(args);
    EXPECT_EQ(r.code, 2) << needle << " -> " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << needle << " -> " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

// --copies L: the file's robot in L sections (scenario/sectioned_copies.hpp),
// for every command that loads a problem; refused with a scenario.
TEST(CliScene, CopiesPutTheFilesRobotInSections) {
  const std::string cfg = std::string(NNCD_DATA_DIR) + "/problems/wall_hole.cfg";
  const CliResult r = run({"scene", "--problem", cfg, "--copies", "3", "--copies-seed", "4"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json["robots"], 3);
  EXPECT_EQ(json["space"], "SE3^3");
  EXPECT_EQ(json["robot_bounds"].size(), 3u);
  EXPECT_EQ(json["name"], cfg + "#copies=3,seed=4");
  const CliResult plan = run({"plan", "--planner", "rrt_star", "--problem", cfg, "--copies", "2", "--n", "300"});
  ASSERT_EQ(plan.code, 0) << plan.err;
  EXPECT_EQ(nlohmann::json::parse(plan.out)["dimension"], 12);
  const CliResult bad = run({"scene", "--scenario", "cubicles", "--copies", "2"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--copies applies to --problem FILE.cfg"), std::string::npos) << bad.err;
  const CliResult many = run({"scene", "--problem", cfg, "--copies", "99"});
  EXPECT_EQ(many.code, 2);
  EXPECT_NE(many.err.find("--copies: copies=99 is out of range; accepted: 1..16"), std::string::npos) << many.err;
}

TEST(CliScene, ExportsAnObjWithMFacesAndSummarises) {
  const std::string out = ::testing::TempDir() + "grid3d.obj";
  const CliResult r = run({"scene", "--scenario", "grid3d:cells=3", "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json["name"], make_scenario("grid3d:cells=3").name);
  EXPECT_EQ(json["space"], "SE3^2");
  EXPECT_EQ(json["dimension"], 12);
  std::ifstream obj(out);
  std::string line;
  std::size_t faces = 0, objects = 0;
  while (std::getline(obj, line)) {
    faces += line.rfind("f ", 0) == 0;
    objects += line.rfind("o ", 0) == 0;
  }
  EXPECT_EQ(faces, json["m"].get<std::size_t>());
  EXPECT_EQ(objects, 3u);  // the world and two robots

  const CliResult cfg = run({"scene", "--problem", data_file("problems/maze_planar.cfg")});
  ASSERT_EQ(cfg.code, 0) << cfg.err;
  EXPECT_EQ(nlohmann::json::parse(cfg.out)["space"], "SE2");

  const CliResult list = run({"scene", "--list"});
  for (const std::string& name : scenario_names()) EXPECT_NE(list.out.find(name + ":"), std::string::npos) << name;
  const CliResult unwritable = run({"scene", "--scenario", "grid3d", "--out", "/no/such/dir/x.obj"});
  EXPECT_EQ(unwritable.code, 2);
  EXPECT_NE(unwritable.err.find("/no/such/dir/x.obj"), std::string::npos) << unwritable.err;
}

}  // namespace
}  // namespace nncd

namespace nncd {
namespace {

TEST(CliPlan, PrintsTheDocumentedJson) {
  const CliResult r = run({"plan", "--planner", "sprm_star", "--scenario", "hypercube:d=2,mu=0.25", "--n", "500"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json["planner"], "sprm_star");
  EXPECT_EQ(json["scenario"], "hypercube:d=2,mu=0.25");
  EXPECT_EQ(json["dimension"], 2);
  EXPECT_EQ(json["n"], 500);
  ASSERT_TRUE(json["solved"].get<bool>());
  EXPECT_GT(json["cost"].get<double>(), std::sqrt(2.0) - 1e-9);  // no shorter than the straight line
  EXPECT_EQ(json["path"].front(), nlohmann::json::parse("[0.0, 0.0]"));
  EXPECT_EQ(json["path"].back(), nlohmann::json::parse("[1.0, 1.0]"));
  for (const char* key : {"nn", "knn", "rnn", "ap", "nn_total", "cd", "lp", "cd_in_lp", "graph", "other", "total"})
    EXPECT_GE(json["time_s"][key].get<double>(), 0.0) << key;
  const auto& counts = json["counts"];
  // sPRM*: one CD per sample (+ start and goal) outside LP, one AP call.
  EXPECT_EQ(counts["cd"].get<long>() - counts["cd_in_lp"].get<long>(), 502);
  EXPECT_EQ(counts["ap"], 1);
  EXPECT_EQ(counts["rnn"], 0);
  EXPECT_EQ(json["neighborhoods"], "all-pairs");
  EXPECT_GT(counts["lp"].get<long>(), 0);
  EXPECT_GT(json["radius"].get<double>(), 0.0);
  EXPECT_GT(json["clock_overhead_ns"].get<double>(), 0.0);
  const auto& t = json["time_s"];
  EXPECT_NEAR(t["nn_total"].get<double>(),
              t["nn"].get<double>() + t["knn"].get<double>() + t["rnn"].get<double>() + t["ap"].get<double>(), 1e-12);
  EXPECT_GT(t["ap"].get<double>(), 0.0);
  EXPECT_NEAR(json["chi"].get<double>(), t["nn_total"].get<double>() / t["cd"].get<double>(), 1e-9);

  const CliResult lazy = run(
      {"plan", "--planner", "lazy_sprm_star", "--scenario", "hypercube:d=2,mu=0.25", "--n", "500", "--connect", "knn"});
  ASSERT_EQ(lazy.code, 0) << lazy.err;
  const auto lazy_json = nlohmann::json::parse(lazy.out);
  EXPECT_TRUE(lazy_json["solved"].get<bool>());
  EXPECT_LT(lazy_json["counts"]["lp"].get<long>(), counts["lp"].get<long>());
}

// Every planner of the issue through the CLI, with every connection scheme:
// solved on the unit square, a path from start to goal, the counts the
// structure implies, iterations for the tree planners.
TEST(CliPlan, EveryPlannerWithEveryConnectionScheme) {
  for (const char* planner : {"sprm_star", "lazy_sprm_star", "rrt_star", "lbt_rrt", "fmt_star", "mplb"})
    for (const char* connect : {"rnn", "knn", "rnn-heuristic"}) {
      SCOPED_TRACE(std::string(planner) + " " + connect);
      const bool tree = std::string(planner).find("rrt") != std::string::npos;
      const CliResult r = run({"plan", "--planner", planner, "--scenario", "hypercube:d=2,mu=0.25", "--connect",
                               connect, tree ? "--iterations" : "--n", tree ? "2000" : "600", "--eta", "1.5"});
      ASSERT_EQ(r.code, 0) << r.err;
      const auto json = nlohmann::json::parse(r.out);
      EXPECT_EQ(json["planner"], planner);
      EXPECT_EQ(json["connect"], connect);
      ASSERT_TRUE(json["solved"].get<bool>());
      EXPECT_GE(json["cost"].get<double>(), 2.0 * std::hypot(0.25, 0.75) - 1e-9);
      EXPECT_EQ(json["path"].front(), nlohmann::json::parse("[0.0, 0.0]"));
      EXPECT_EQ(json["path"].back(), nlohmann::json::parse("[1.0, 1.0]"));
      EXPECT_EQ(json.contains("iterations"), tree);
      EXPECT_EQ(json.contains("radius"), std::string(connect) != "knn");
      EXPECT_GT(json["counts"]["cd"].get<long>(), 0);
      EXPECT_GT(json["counts"]["lp"].get<long>(), 0);
      EXPECT_GE(json["counts"]["cd"].get<long>(), json["counts"]["cd_in_lp"].get<long>());
      if (tree) {
        EXPECT_GT(json["counts"]["nn"].get<long>(), 0);
        EXPECT_EQ(json["counts"]["lp"].get<long>(),
                  json["counts"]["lp_a"].get<long>() + json["counts"]["lp_b"].get<long>());
      }
    }
}

// In motion (the default, OMPL's order), every steered state is one LP-A
// and its check is inside LP: CD outside LP is start and goal alone.
// Separate: one CD call more per state, the same tree.
TEST(CliPlan, NewStateCheckIsRecordedAndCountedAsOmpl) {
  std::map<std::string, nlohmann::json> runs;
  for (const char* check : {"", "in-motion", "separate"}) {
    std::vector<std::string> args = {"plan", "--planner", "rrt_star", "--scenario", "hypercube:d=4,mu=0.25",
                                     "--n",  "500"};
    if (*check) args.insert(args.end(), {"--new-state-check", check});
    const CliResult r = run(args);
    ASSERT_EQ(r.code, 0) << r.err;
    runs[check] = nlohmann::json::parse(r.out);
  }
  EXPECT_EQ(runs[""]["new_state_check"], "in-motion");
  EXPECT_EQ(runs["separate"]["new_state_check"], "separate");
  EXPECT_EQ(runs[""]["counts"], runs["in-motion"]["counts"]);
  const auto& in_motion = runs["in-motion"]["counts"];
  const auto& separate = runs["separate"]["counts"];
  EXPECT_EQ(in_motion["cd"].get<long>() - in_motion["cd_in_lp"].get<long>(), 2);
  EXPECT_GT(separate["cd"].get<long>() - separate["cd_in_lp"].get<long>(), 2);
  EXPECT_GT(in_motion["lp_a"].get<long>(), separate["lp_a"].get<long>());
  EXPECT_LT(in_motion["cd"].get<long>(), separate["cd"].get<long>());
  EXPECT_EQ(runs["in-motion"]["path"], runs["separate"]["path"]);
  EXPECT_EQ(runs["in-motion"]["cost"], runs["separate"]["cost"]);
}

// Batch planners: one AP call by default, n R-NN queries with
// --neighborhoods per-vertex; the same roadmap either way.
TEST(CliPlan, NeighborhoodsAreOneApCallOrOneQueryPerVertex) {
  for (const char* planner : {"sprm_star", "lazy_sprm_star", "fmt_star", "mplb"}) {
    SCOPED_TRACE(planner);
    std::map<std::string, nlohmann::json> runs;
    for (const char* how : {"", "all-pairs", "per-vertex"}) {
      std::vector<std::string> args = {"plan", "--planner", planner, "--scenario", "hypercube:d=4,mu=0.25",
                                       "--n",  "600"};
      if (*how) args.insert(args.end(), {"--neighborhoods", how});
      const CliResult r = run(args);
      ASSERT_EQ(r.code, 0) << r.err;
      runs[how] = nlohmann::json::parse(r.out);
    }
    // auto: all pairs, except for FMT*, which asks on demand.
    const bool on_demand = std::string(planner) == "fmt_star";
    EXPECT_EQ(runs[""]["neighborhoods"], on_demand ? "per-vertex" : "all-pairs");
    EXPECT_EQ(runs[""]["counts"], runs[on_demand ? "per-vertex" : "all-pairs"]["counts"]);
    EXPECT_EQ(runs["all-pairs"]["neighborhoods"], "all-pairs");
    EXPECT_EQ(runs["per-vertex"]["neighborhoods"], "per-vertex");
    const auto& ap = runs["all-pairs"]["counts"];
    const auto& per_vertex = runs["per-vertex"]["counts"];
    EXPECT_GE(ap["ap"].get<long>(), 1);
    EXPECT_EQ(ap["rnn"].get<long>(), 0);
    EXPECT_EQ(per_vertex["ap"].get<long>(), 0);
    EXPECT_GT(per_vertex["rnn"].get<long>(), 0);
    EXPECT_EQ(ap["lp"], per_vertex["lp"]);
    EXPECT_EQ(ap["cd"], per_vertex["cd"]);
    EXPECT_EQ(runs["all-pairs"]["path"], runs["per-vertex"]["path"]);
    EXPECT_EQ(runs["all-pairs"]["edges"], runs["per-vertex"]["edges"]);
  }
  const CliResult r = run({"plan", "--planner", "rrt_star", "--scenario", "hypercube:d=4,mu=0.25", "--n", "100"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out).contains("neighborhoods"));
  // K-NN has no batch form: the record says per vertex, and no AP is made.
  const CliResult knn =
      run({"plan", "--planner", "sprm_star", "--scenario", "hypercube:d=4,mu=0.25", "--n", "300", "--connect", "knn"});
  ASSERT_EQ(knn.code, 0) << knn.err;
  const auto knn_json = nlohmann::json::parse(knn.out);
  EXPECT_EQ(knn_json["neighborhoods"], "per-vertex");
  EXPECT_EQ(knn_json["counts"]["ap"], 0);
}

// random_grid is designed for one radius; every batch planner tells it its
// own (MPLB one per batch, each larger than the last batch's) before it
// builds, so none asks beyond the design.
TEST(CliPlan, RandomGridServesEveryBatchPlannersRadius) {
  for (const char* planner : {"sprm_star", "lazy_sprm_star", "fmt_star", "mplb"})
    for (const char* how : {"all-pairs", "per-vertex"}) {
      SCOPED_TRACE(std::string(planner) + " " + how);
      const CliResult r = run({"plan", "--planner", planner, "--scenario", "hypercube:d=4,mu=0.25", "--n", "800",
                               "--nn", "random_grid", "--neighborhoods", how});
      ASSERT_EQ(r.code, 0) << r.err;
      const auto json = nlohmann::json::parse(r.out);
      EXPECT_TRUE(json["solved"].get<bool>());
      EXPECT_EQ(json["nn_backend"], "random_grid");
    }
}

TEST(CliPlan, BadArgumentsExitTwo) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"plan", "--planner", "prm", "--scenario", "grid3d"}, "'prm' is not available"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--iterations", "100"}, "--iterations"},
      {{"plan", "--planner", "rrt_star", "--scenario", "grid3d", "--n", "10", "--iterations", "100"}, "--n"},
      {{"plan", "--planner", "rrt_star", "--scenario", "grid3d", "--iterations", "0"}, "--iterations"},
      {{"plan", "--planner", "rrt_star", "--scenario", "grid3d", "--iterations", "-1"}, "--iterations"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--res", "-0.1"}, "--res: expected a positive"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--step", "0"}, "--step: expected a positive"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--res", "nan"}, "--res"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--connect", "all"}, "all"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--res", "0.01", "--step", "0.1"}, "--step"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--nn", "octree"}, "octree"},
      {{"plan", "--planner", "sprm_star"}, "exactly one of"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--new-state-check", "separate"},
       "rrt_star and lbt_rrt"},
      {{"plan", "--planner", "rrt_star", "--scenario", "grid3d", "--new-state-check", "before"}, "'before'"},
      {{"plan", "--planner", "rrt_star", "--scenario", "grid3d", "--neighborhoods", "per-vertex"},
       "--neighborhoods applies to batch planners, not rrt_star"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--neighborhoods", "ap"},
       "unknown neighbourhood query 'ap': expected auto, all-pairs or per-vertex"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--connect", "knn", "--neighborhoods", "all-pairs"},
       "--neighborhoods all-pairs needs R-NN"},
      {{"plan", "--planner", "sprm_star", "--scenario", "hypercube:d=4", "--checker", "box"},
       "checker box does not check the hypercube (expected: hypercube)"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--checker", "hypercube"},
       "checker hypercube does not check a rigid-body scene (expected one of: fcl, box, ccd_gjk, ccd_mpr, "
       "omplapp_fcl)"},
      {{"plan", "--planner", "rrt_star", "--scenario", "grid3d", "--nn", "random_grid"},
       "--nn random_grid does not answer nearest queries, which rrt_star asks"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--nn", "random_grid", "--connect", "knn"},
       "--nn random_grid does not answer knn queries, which sprm_star with --connect knn asks"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--nn", "kd_tree", "--nn-option", "leaf_size=-3"},
       "kd_tree: option leaf_size=-3"},
      // Naming no backend is naming the default, whose options are checked.
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--nn-option", "min_tree_size=0"},
       default_nn_backend() + ": option min_tree_size=0"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--inflate", "--checker-option", "margin=0.1"},
       "give --inflate or --checker-option margin=..., not both"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--inflation", "motion"},
       "--inflation applies with --inflate"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--inflate", "--inflation", "swept"},
       "--inflation: 'swept' is not a mode; expected motion"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--checker", "box", "--inflate"},
       "--inflate: the box checker takes no per-motion margins; give --inflation uniform"},
      {{"plan", "--planner", "sprm_star", "--scenario", "grid3d", "--checker", "box", "--checker-option", "bv=OBB"},
       "--checker-option: box: unknown option 'bv' (expected one of: margin)"},
  };
  for (const auto& [args, needle] : cases) {
    const CliResult r = run(args);
    EXPECT_EQ(r.code, 2) << needle << " -> " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << needle << " -> " << r.err;
  }
}

}  // namespace
}  // namespace nncd

namespace nncd {
namespace {

namespace fs = std::filesystem;

// Study shard files in a fresh directory: a header and job lines as
// tools/study.py writes them.
class CliMerge : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("nncd_test_merge_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string header(int index, int count, const std::string& manifest = "ab12") {
    nlohmann::ordered_json h;
    h["nncd_study"] = 1;
    h["mode"] = "quick";
    h["manifest"] = manifest;
    h["jobs_total"] = 4;
    h["shard"] = {{"index", index}, {"count", count}};
    h["machine"] = {{"hostname", "box" + std::to_string(index)}};
    h["started"] = "2026-12-13T10:0" + std::to_string(index) + ":00";
    return h.dump();
  }
  // Job k: a solved or unsolved run, job 3 an error.
  static std::string job(int k, double wall = 0.5) {
    nlohmann::ordered_json j;
    j["job"] = {{"index", k},
                {"id", "fig4/N=" + std::to_string(10 * (k + 1)) + "/seed=" + std::to_string(k)},
                {"experiment", "fig4"},
                {"point", {{"N", 10 * (k + 1)}, {"scenario", "cubicles"}}},
                {"seed", k},
                {"argv", {"plan", "--planner", "sprm_star"}},
                {"log", {{"experiment", "fig4 cubicles"}, {"planner", k % 2 ? "geometric_sPRMstar" : "nncd_lazy"}}}};
    j["wall_s"] = wall;
    if (k == 3) {
      j["error"] = "nncd plan: exit 1";
    } else {
      j["result"] = {{"planner", "sprm_star"},
                     {"solved", k != 2},
                     {"cost", k != 2 ? nlohmann::json(1.5 + k) : nullptr},
                     {"path", {{0.0, 0.0}, {1.0, 1.0}}},
                     {"vertices", 12},
                     {"edges", 30},
                     {"chi", 0.25},
                     {"time_s", {{"nn", 0.01}, {"cd", 0.04}, {"total", 0.1}}},
                     {"counts", {{"nn", 5}, {"cd", 50}}}};
    }
    return j.dump();
  }
  std::string write(const std::string& name, const std::vector<std::string>& lines) const {
    std::string text;
    for (const std::string& line : lines) text += line + "\n";
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string read(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // The job lines of a merged file (all but the header).
  static std::vector<std::string> jobs_of(const std::string& file) {
    std::istringstream in(read(file));
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    if (!lines.empty()) lines.erase(lines.begin());
    return lines;
  }

  fs::path dir_;
};

TEST_F(CliMerge, ShardsInAnyOrderGiveTheUnshardedJobsAndReMergeToThemselves) {
  const std::string whole = write("whole.jsonl", {header(0, 1), job(2), job(0), job(3), job(1), ""});
  const std::string a = write("a.jsonl", {header(0, 2), job(2), job(0)});
  const std::string b = write("b.jsonl", {header(1, 2), job(3), job(1), "", ""});
  const CliResult ab = run({"merge", "--out", path("ab.jsonl"), a, b});
  ASSERT_EQ(ab.code, 0) << ab.err;
  const CliResult ba = run({"merge", b, a, "--out", path("ba.jsonl")});
  ASSERT_EQ(ba.code, 0) << ba.err;
  EXPECT_EQ(read(path("ab.jsonl")), read(path("ba.jsonl")));
  const auto summary = nlohmann::json::parse(ab.out);
  EXPECT_EQ(summary["jobs"], 4);
  EXPECT_EQ(summary["jobs_missing"], 0);
  EXPECT_EQ(summary["shards"], 2);

  ASSERT_EQ(run({"merge", "--out", path("w.jsonl"), whole}).code, 0);
  const std::vector<std::string> expected = {job(0), job(1), job(2), job(3)};
  EXPECT_EQ(jobs_of(path("w.jsonl")), expected);
  EXPECT_EQ(jobs_of(path("ab.jsonl")), expected);

  const auto merged = nlohmann::json::parse(read(path("ab.jsonl")).substr(0, read(path("ab.jsonl")).find('\n')));
  EXPECT_EQ(merged["shard"], nlohmann::json::parse(R"({"index": 0, "count": 1})"));
  ASSERT_EQ(merged["merged_from"].size(), 2u);
  EXPECT_EQ(merged["merged_from"][1], nlohmann::json::parse(header(1, 2)));
  // A merged file is a shard file: merging it alone gives it back.
  ASSERT_EQ(run({"merge", "--out", path("again.jsonl"), path("ab.jsonl")}).code, 0);
  EXPECT_EQ(read(path("again.jsonl")), read(path("ab.jsonl")));
}

TEST_F(CliMerge, RepeatedJobsMustBeIdentical) {
  const std::string a = write("a.jsonl", {header(0, 2), job(0), job(1), job(0)});
  const std::string b = write("b.jsonl", {header(1, 2), job(2), job(3), job(1)});
  const CliResult same = run({"merge", "--out", path("m.jsonl"), a, b});
  ASSERT_EQ(same.code, 0) << same.err;
  EXPECT_EQ(jobs_of(path("m.jsonl")), (std::vector<std::string>{job(0), job(1), job(2), job(3)}));

  const std::string c = write("c.jsonl", {header(1, 2), job(2), job(3), job(1, 0.75)});
  const CliResult conflict = run({"merge", "--out", path("m.jsonl"), a, c});
  EXPECT_EQ(conflict.code, 2);
  EXPECT_NE(conflict.err.find(c + ":4"), std::string::npos) << conflict.err;
  EXPECT_NE(conflict.err.find(a + ":3"), std::string::npos) << conflict.err;
}

TEST_F(CliMerge, BadInputNamesTheFileAndLine) {
  const std::string a = write("a.jsonl", {header(0, 2), job(0), job(2)});
  const std::string other = write("other.jsonl", {header(1, 2, "cd34"), job(1), job(3)});
  const std::string twice = write("twice.jsonl", {header(0, 2), job(1), job(3)});
  const std::string malformed = write("bad.jsonl", {header(1, 2), job(1), "{\"job\": {\"index\": 3,", job(3)});
  const std::string range = write("range.jsonl", {header(1, 2), job(1), job(7)});
  std::string no_id = job(1);
  no_id.replace(no_id.find("\"id\""), 4, "\"name\"");
  const std::string missing_key = write("noid.jsonl", {header(1, 2), no_id});
  const std::string wrong_type = write("type.jsonl", {header(1, 2), R"({"job": {"index": "1", "id": "x"}})"});
  const std::string no_header = write("nohead.jsonl", {job(1)});
  const std::string blank = write("blank.jsonl", {header(1, 2), job(1), "", job(3)});
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{a, other}, {"manifest", a, other}},
      {{a, twice}, {"shard index 0", a, twice}},
      {{a, malformed}, {malformed + ":3", "malformed JSON"}},
      {{a, range}, {range + ":3", "out of range"}},
      {{a, missing_key}, {missing_key + ":2", "\"id\""}},
      {{a, wrong_type}, {wrong_type + ":2", "\"index\"", "integer"}},
      {{no_header}, {no_header + ":1", "header"}},
      {{a, blank}, {blank + ":3", "blank line"}},
      {{a, path("absent.jsonl")}, {"absent.jsonl", "cannot open"}},
  };
  for (const auto& [files, needles] : cases) {
    std::vector<std::string> args = {"merge", "--out", path("m.jsonl")};
    args.insert(args.end(), files.begin(), files.end());
    const CliResult r = run(args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const std::string& needle : needles)
      EXPECT_NE(r.err.find(needle), std::string::npos) << needle << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(path("m.jsonl")));
}

TEST_F(CliMerge, MissingJobsAreAnErrorUnlessPartialIsAllowed) {
  const std::string a = write("a.jsonl", {header(0, 2), job(0), job(2)});
  const CliResult r = run({"merge", "--out", path("m.jsonl"), a});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("2 of 4 jobs missing (indices 1, 3)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("shards not given: 1 of 2"), std::string::npos) << r.err;
  const CliResult partial = run({"merge", "--allow-partial", "--out", path("m.jsonl"), a});
  ASSERT_EQ(partial.code, 0) << partial.err;
  EXPECT_EQ(jobs_of(path("m.jsonl")), (std::vector<std::string>{job(0), job(2)}));
  EXPECT_EQ(nlohmann::json::parse(partial.out)["jobs_missing"], 2);
  // Still partial when merged again.
  EXPECT_EQ(run({"merge", "--out", path("m2.jsonl"), path("m.jsonl")}).code, 2);
}

TEST_F(CliMerge, OmplLogsOnePerExperimentOneRunPerJob) {
  const std::string a = write("a.jsonl", {header(0, 1), job(0), job(1), job(2), job(3)});
  const CliResult r = run({"merge", "--out", path("m.jsonl"), "--ompl-log", path("logs"), a});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string log = read(path("logs/fig4_cubicles.log"));
  EXPECT_EQ(log.rfind("OMPL version 1.5.2\nExperiment fig4_cubicles\n0 experiment properties\nRunning on box0\n", 0),
            0u)
      << log;
  EXPECT_NE(log.find("\n2 planners\nnncd_lazy\n"), std::string::npos) << log;
  // The error job is a crashed, unsolved run with no time.
  EXPECT_NE(log.find("status ENUM\ntime REAL\nvertices INTEGER\nwall time REAL\n2 runs\n"), std::string::npos) << log;
  EXPECT_NE(log.find("point scenario = cubicles\n"), std::string::npos) << log;
  // Lower case: the point's "N" is `point n`, the column a log whose point
  // says "n" also has (SQLite's column names ignore case).
  EXPECT_NE(log.find("\npoint n INTEGER\n"), std::string::npos) << log;
  EXPECT_EQ(log.find("point N"), std::string::npos) << log;
  EXPECT_NE(log.find("best cost REAL\ncd count INTEGER\ncd time REAL\nchi REAL\n"), std::string::npos) << log;
  // solved 0, status Crash, time and vertices empty, wall time 0.5
  EXPECT_NE(log.find("; 0; 7; ; ; 0.5; \n"), std::string::npos) << log;
  EXPECT_EQ(log.substr(log.size() - 2), ".\n");

  std::string no_log = job(1);
  no_log.replace(no_log.find("\"log\""), 5, "\"logs\"");
  const std::string b = write("b.jsonl", {header(0, 1), job(0), no_log});
  const CliResult bad = run({"merge", "--allow-partial", "--out", path("m.jsonl"), "--ompl-log", path("logs"), b});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find(b + ":3"), std::string::npos) << bad.err;
}

// The path of a solved `nncd plan` record passes the independent check of
// `scenario`'s real robots at resolution `res`.
void expect_recorded_path_valid(const nlohmann::json& record, const std::string& scenario, double res) {
  PlannerResult result;
  result.solved = true;
  result.cost = record["cost"].get<double>();
  result.path = record["path"].get<std::vector<std::vector<double>>>();
  PlannerOptions options;
  options.spacing = MotionSpacing::resolution(res);
  testing_planners::expect_valid_path(make_scenario(scenario), options, result);
}

// --inflate --inflation uniform: the margin is linear in --res
// (resolution_inflation_margin), so it doubles with it, and the path found
// with it is valid for the real robot checked finely.
TEST(CliPlan, InflateGrowsWithTheResolutionAndKeepsThePathValid) {
  const auto plan = [](const std::string& res, const std::string& n) {
    const CliResult r = run({"plan", "--planner", "lazy_sprm_star", "--scenario", "cubicles:robots=1", "--n", n,
                             "--res", res, "--inflate", "--inflation", "uniform"});
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const auto coarse = plan("0.004", "2"), fine = plan("0.002", "2000");
  const double margin = fine["margin"].get<double>();
  EXPECT_GT(margin, 0.0);
  EXPECT_NEAR(coarse["margin"].get<double>(), 2 * margin, 1e-12);
  const CliResult plain = run({"plan", "--planner", "lazy_sprm_star", "--scenario", "cubicles:robots=1", "--n", "2"});
  EXPECT_EQ(nlohmann::json::parse(plain.out)["margin"], 0.0);
  // A margin given as the checker's option is recorded as --inflate's is.
  const CliResult given = run({"plan", "--planner", "lazy_sprm_star", "--scenario", "cubicles:robots=1", "--n", "2",
                               "--checker-option", "margin=0.0125"});
  ASSERT_EQ(given.code, 0) << given.err;
  EXPECT_EQ(nlohmann::json::parse(given.out)["margin"], 0.0125);

  ASSERT_TRUE(fine["solved"].get<bool>());
  expect_recorded_path_valid(fine, "cubicles:robots=1", 0.002);
}

// --inflate (per motion, the default): the checker keeps its own margin,
// each motion's checked states get what the robot sweeps on it; the path
// is valid for the real robot checked twenty times finer; and at a RES
// where one uniform margin leaves RRT*'s tree stuck near the start, the
// per-motion margins let it grow; on both stacks.
TEST(CliPlan, InflatePerMotionKeepsThePathValidWhereOneMarginStalls) {
  const auto plan = [](const std::vector<std::string>& extra) {
    std::vector<std::string> argv = {
        "plan", "--planner", "rrt_star", "--scenario", "cubicles:robots=1,scale=25,sections=1",
        "--n",  "3000",      "--res",    "0.04"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const CliResult r = run(argv);
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const auto motion = plan({"--inflate"}), uniform = plan({"--inflate", "--inflation", "uniform"});
  EXPECT_EQ(motion["inflation"], "motion");
  EXPECT_EQ(motion["margin"], 0.0);
  EXPECT_GT(motion["sweep_margin_max"].get<double>(), 0.0);
  EXPECT_EQ(uniform["inflation"], "uniform");
  EXPECT_GT(uniform["margin"].get<double>(), 0.0);
  EXPECT_EQ(uniform.count("sweep_margin_max"), 0u);
  EXPECT_GT(motion["vertices"].get<int>(), 2 * uniform["vertices"].get<int>());
  ASSERT_TRUE(motion["solved"].get<bool>());
  expect_recorded_path_valid(motion, "cubicles:robots=1,scale=25,sections=1", 0.002);
  EXPECT_EQ(plan({})["inflation"], "none");

  // The OMPL stack: the same margins in its motion validator, the same order.
  const auto ompl_motion = plan({"--inflate", "--stack", "ompl", "--connect", "rnn"});
  EXPECT_EQ(ompl_motion["inflation"], "motion");
  EXPECT_EQ(ompl_motion["margin"], 0.0);
  EXPECT_GT(ompl_motion["sweep_margin_max"].get<double>(), 0.0);
  const auto ompl_uniform = plan({"--inflate", "--inflation", "uniform", "--stack", "ompl", "--connect", "rnn"});
  EXPECT_EQ(ompl_uniform["margin"], uniform["margin"]);
  EXPECT_EQ(ompl_uniform.count("sweep_margin_max"), 0u);
  EXPECT_GT(ompl_motion["vertices"].get<double>(), 1.5 * ompl_uniform["vertices"].get<double>());
  if (ompl_motion["solved"].get<bool>())
    expect_recorded_path_valid(ompl_motion, "cubicles:robots=1,scale=25,sections=1", 0.002);
  const CliResult box = run({"plan", "--stack", "ompl", "--planner", "rrt_star", "--scenario", "cubicles:robots=1",
                             "--checker", "box", "--inflate"});
  EXPECT_EQ(box.code, 2);
  EXPECT_NE(box.err.find("--inflate: the box checker takes no per-motion margins"), std::string::npos) << box.err;
}

// --stack ompl: OMPL's planner of each algorithm, profiled into the same
// record; its path passes the independent check; n is what
// nncd/ompl/planners.hpp says (iterations: one nearest per iteration;
// milestones: n + 2 states in the structure); the same seed, the same run.
TEST(CliPlanOmplStack, EveryOmplPlannerRunsProfiledAndItsPathIsValid) {
  const std::map<std::string, std::string> ompl_name = {{"sprm_star", "PRMstar"},
                                                        {"lazy_sprm_star", "LazyPRMstar"},
                                                        {"rrt_star", "RRTstar"},
                                                        {"lbt_rrt", "LBTRRT"},
                                                        {"fmt_star", "FMT"}};
  const Problem problem = make_scenario("hypercube:d=2,mu=0.25");
  for (const auto& [planner, ompl] : ompl_name) {
    SCOPED_TRACE(planner);
    const bool tree = planner == "rrt_star" || planner == "lbt_rrt";
    const CliResult r = run({"plan", "--stack", "ompl", "--planner", planner, "--scenario", problem.name, "--n",
                             tree ? "1500" : "400", "--seed", "3"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto json = nlohmann::json::parse(r.out);
    EXPECT_EQ(json["stack"], "ompl");
    EXPECT_EQ(json["planner"], planner);
    EXPECT_EQ(json["ompl_planner"], ompl);
    EXPECT_EQ(json["connect"], "knn");
    EXPECT_EQ(json["nn_backend"], "ompl_gnat");
    EXPECT_EQ(json["nn_structure"], "ompl::NearestNeighborsGNATNoThreadSafety");
    EXPECT_EQ(json["checker"], "hypercube");
    EXPECT_EQ(json.contains("iterations"), tree);
    if (tree) {
      EXPECT_EQ(json["counts"]["nn"].get<long>(), 1500);
    } else if (planner == "fmt_star") {
      EXPECT_EQ(json["vertices"].get<long>(), 402);
    } else {
      EXPECT_GE(json["counts"]["nn_upkeep"].get<long>(), 402);
    }
    EXPECT_GT(json["counts"]["cd_in_lp"].get<long>(), 0);
    EXPECT_GT(json["time_s"]["nn_total"].get<double>(), 0.0);
    EXPECT_GT(json["time_s"]["cd"].get<double>(), 0.0);
    ASSERT_TRUE(json["solved"].get<bool>());
    expect_recorded_path_valid(json, problem.name, 0.01);
  }
}

TEST(CliPlanOmplStack, SameSeedSameRunAndTheChosenNnAndConnection) {
  const auto plan = [](std::vector<std::string> extra) {
    std::vector<std::string> args = {
        "plan", "--stack", "ompl", "--planner", "rrt_star", "--scenario", "cubicles:robots=1,scale=25", "--n", "400"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = run(args);
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const auto a = plan({"--seed", "2"}), b = plan({"--seed", "2"}), c = plan({"--seed", "9"});
  EXPECT_EQ(a["counts"], b["counts"]);
  EXPECT_EQ(a["vertices"], b["vertices"]);
  EXPECT_NE(a["counts"], c["counts"]);
  EXPECT_EQ(a["checker"], "fcl");
  const auto kd =
      plan({"--nn", "kd_tree", "--connect", "rnn", "--inflate", "--inflation", "uniform", "--res", "0.005"});
  EXPECT_EQ(kd["nn_backend"], "kd_tree");
  EXPECT_EQ(kd["nn_structure"], "kd_tree");
  EXPECT_EQ(kd["connect"], "rnn");
  EXPECT_EQ(kd["counts"]["knn"], 0);
  EXPECT_GT(kd["counts"]["rnn"].get<long>(), 0);
  EXPECT_EQ(kd["margin"].get<double>(),
            problem_inflation_margin(make_scenario("cubicles:robots=1,scale=25"), MotionSpacing::resolution(0.005)));
}

// R-NN on OMPL's roadmap planners is nncd's rule at Eq. 1's radius: one
// R-NN query per milestone, no K-NN, the record says so (with eta), and the
// path passes the independent check; eta = 2 gives more edges.
TEST(CliPlanOmplStack, RoadmapPlannersTakeEq1sRadiusAndTheHeuristic) {
  const Problem problem = make_scenario("hypercube:d=3,mu=0.25");
  for (const std::string planner : {"sprm_star", "lazy_sprm_star"}) {
    SCOPED_TRACE(planner);
    const auto plan = [&](std::vector<std::string> extra) {
      std::vector<std::string> args = {"plan",       "--stack", "ompl", "--planner", planner, "--scenario",
                                       problem.name, "--n",     "400",  "--seed",    "4"};
      args.insert(args.end(), extra.begin(), extra.end());
      const CliResult r = run(args);
      EXPECT_EQ(r.code, 0) << r.err;
      return nlohmann::json::parse(r.out);
    };
    const auto rnn = plan({"--connect", "rnn"});
    EXPECT_EQ(rnn["connect"], "rnn");
    EXPECT_EQ(rnn["radius_rule"], "eq1");
    EXPECT_EQ(rnn["eta"].get<double>(), 1.0);
    EXPECT_EQ(rnn["counts"]["knn"], 0);
    EXPECT_GE(rnn["counts"]["rnn"].get<long>(), 402);
    EXPECT_GT(rnn["edges"].get<long>(), 0);
    ASSERT_TRUE(rnn["solved"].get<bool>());
    expect_recorded_path_valid(rnn, problem.name, 0.01);
    const auto wide = plan({"--connect", "rnn", "--eta", "2"});
    EXPECT_EQ(wide["eta"].get<double>(), 2.0);
    EXPECT_GT(wide["edges"].get<long>(), rnn["edges"].get<long>());
    // R^3 has no compact factor: the heuristic is plain R-NN, the same
    // roadmap (GNAT's own work, dist_evals, varies with PRM's solution thread).
    const auto heuristic = plan({"--connect", "rnn-heuristic"});
    EXPECT_EQ(heuristic["connect"], "rnn-heuristic");
    for (const char* key : {"rnn", "lp", "cd_in_lp"}) EXPECT_EQ(heuristic["counts"][key], rnn["counts"][key]) << key;
    EXPECT_EQ(heuristic["edges"], rnn["edges"]);
  }
}

TEST(CliPlanOmplStack, WhatOmplCannotRunExitsTwoNamingIt) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--planner", "mplb"}, "mplb has no OMPL 1.5 planner; OMPL has sprm_star (PRMstar)"},
      {{"--planner", "lbt_rrt", "--connect", "rnn"}, "OMPL's LBTRRT connects by K-NN only"},
      {{"--planner", "rrt_star", "--connect", "rnn-heuristic"}, "OMPL's RRTstar has its own R-NN radius"},
      {{"--planner", "rrt_star", "--step", "0.1"}, "give --res, not --step"},
      {{"--planner", "rrt_star", "--connect", "rnn", "--eta", "2"}, "--eta is Eq. 1's factor"},
      {{"--planner", "sprm_star", "--eta", "1"}, "OMPL's PRMstar with K-NN uses its own constants"},
      {{"--planner", "rrt_star", "--new-state-check", "separate"}, "checks the new state in the motion"},
      {{"--planner", "sprm_star", "--neighborhoods", "all-pairs"}, "one neighbourhood per vertex"},
      {{"--planner", "fmt_star", "--nn", "kd_tree"}, "FMT has no setNearestNeighbors"},
      {{"--planner", "rrt_star", "--nn", "octree"}, "octree"},
      {{"--planner", "rrt_star", "--nn-option", "leaf_size=4"}, "--nn-option"},
      {{"--planner", "rrt_star", "--res", "0"}, "--res: expected a positive"},
  };
  for (const auto& [extra, words] : cases) {
    std::vector<std::string> args = {"plan", "--stack", "ompl", "--scenario", "hypercube:d=2"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = run(args);
    EXPECT_EQ(r.code, 2) << words;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  const CliResult r = run({"plan", "--stack", "paper", "--planner", "rrt_star", "--scenario", "hypercube:d=2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--stack: 'paper' is not a stack; expected nncd"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace nncd
