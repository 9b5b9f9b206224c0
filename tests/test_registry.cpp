// The component registry (core/registry.hpp) and its entries: what each
// entry declares is what the component does, and `nncd list --json` shows
// every entry.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <set>
#include <sstream>

#include "cli.hpp"
#include "nncd/collision/checker_registry.hpp"
#include "nncd/core/error.hpp"
#include "nncd/core/registry.hpp"
#include "nncd/nn/factory.hpp"
#include "nncd/planner/options.hpp"
#include "nncd/planner/registry.hpp"
#include "nncd/scenario/scenario.hpp"
#include "nncd/space/so3.hpp"

namespace nncd {
namespace {

// Each backend's capability words agree with what an index of it reports.
TEST(NnBackendRegistry, CapabilitiesMatchTheIndex) {
  const SO3 space;
  const StateStore store(space.state_size());
  for (const NnBackendEntry& e : nn_backends().entries()) {
    const auto index = make_index(e.info.name, space, store, with_radius(e.info.name, {}, 0.5));
    EXPECT_EQ(index->name(), e.info.name);
    EXPECT_EQ(e.info.has("exact"), index->exact()) << e.info.name;
    EXPECT_NE(e.info.has("exact"), e.info.has("approximate")) << e.info.name;
    for (NnQuery q : {NnQuery::kNearest, NnQuery::kNearestK, NnQuery::kWithin, NnQuery::kAllPairs, NnQuery::kInsert,
                      NnQuery::kRemove})
      EXPECT_EQ(e.info.has(nn_query_capability(q)), index->supports(q)) << e.info.name << " " << nn_query_capability(q);
    // Every option's default is accepted by its own schema.
    EXPECT_NO_THROW(ResolvedOptions(e.info, with_radius(e.info.name, {}, 0.5))) << e.info.name;
  }
}

TEST(NnBackendRegistry, OptionsReachTheBackend) {
  const SO3 space;
  const StateStore store(space.state_size());
  ComponentOptions bad;
  bad.set("bucket_size", 0);
  try {
    make_index("cgal_kd", space, store, bad);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cgal_kd: option bucket_size=0: expected integer in [1, 1048576]"),
              std::string::npos)
        << e.what();
  }
  try {
    make_index("random_grid", space, store);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("random_grid: option 'radius' is required"), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_index("octree", space, store), InputError);
  EXPECT_EQ(with_radius("kd_tree", {}, 0.3).values().size(), 0u);  // kd_tree takes no radius
  EXPECT_EQ(with_radius("random_grid", {}, 0.3).values().at("radius"), "0.3");
}

TEST(Registry, OptionValidation) {
  ComponentInfo info{"thing", "a thing", {}, {}};
  info.options.push_back({"n", OptionSpec::Type::kInt, "count", 1, 10, false, {}, "3"});
  info.options.push_back({"r", OptionSpec::Type::kReal, "radius", 0, 1e9, true, {}, ""});
  info.options.push_back({"mode", OptionSpec::Type::kChoice, "mode", 0, 0, false, {"a", "b"}, "a"});
  ComponentOptions given;
  given.set("r", 0.5);
  const ResolvedOptions ok(info, given);
  EXPECT_EQ(ok.integer("n"), 3);
  EXPECT_EQ(ok.real("r"), 0.5);
  EXPECT_EQ(ok.choice("mode"), "a");
  EXPECT_THROW(ok.real("n"), std::logic_error);  // a type the entry did not declare is a bug
  const auto fails = [&](std::vector<std::string> texts, const std::string& needle) {
    try {
      const ResolvedOptions r(info, ComponentOptions::parse(texts, "--opt"));
      ADD_FAILURE() << needle << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  fails({"n=3"}, "thing: option 'r' is required");
  fails({"r=0"}, "thing: option r=0: expected number in (0, 1e+09]");
  fails({"r=nan"}, "expected number");
  fails({"r=1", "n=11"}, "thing: option n=11: expected integer in [1, 10]");
  fails({"r=1", "n=1e1"}, "option n=1e1: expected integer");
  fails({"r=1", "mode=c"}, "option mode=c: expected one of: a, b");
  fails({"r=1", "x=1"}, "thing: unknown option 'x' (expected one of: n, r, mode)");
  fails({"r=1", "r=2"}, "--opt: option 'r' given twice");
  fails({"=1"}, "--opt: expected key=value, got '=1'");
  EXPECT_THROW((Registry<ConnectionEntry>("x", {connections().entries()[0], connections().entries()[0]})),
               std::logic_error);
}

// Each checker's schema is what it reads: checker_options() fills the
// struct from it, and an option a checker does not read is an error both
// as text and as a CheckerOptions field, never a silent default.
TEST(CheckerRegistry, OptionsFollowTheSchema) {
  ComponentOptions fcl;
  fcl.set("bv", "OBB").set("clearance_field", "off").set("field_cells", 64).set("margin", 0.25);
  const CheckerOptions o = checker_options("fcl", fcl);
  EXPECT_EQ(o.bv, BvKind::kOBB);
  EXPECT_EQ(o.clearance_field, ClearanceFieldMode::kOff);
  EXPECT_EQ(checker_options("fcl", ComponentOptions().set("clearance_field", "on")).clearance_field,
            ClearanceFieldMode::kOn);
  EXPECT_EQ(o.field_cells, 64);
  EXPECT_EQ(o.margin, 0.25);
  const CheckerOptions defaults = checker_options("fcl", {});
  EXPECT_EQ(defaults.bv, CheckerOptions{}.bv);
  EXPECT_EQ(defaults.clearance_field, CheckerOptions{}.clearance_field);
  EXPECT_EQ(checker_options("hypercube", ComponentOptions().set("margin", 0.5)).margin, 0.5);
  const auto fails = [](const auto& make, const std::string& needle) {
    try {
      make();
      ADD_FAILURE() << needle << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  fails([] { checker_options("box", ComponentOptions().set("bv", "OBB")); },
        "box: unknown option 'bv' (expected one of: margin)");
  fails([] { checker_options("fcl", ComponentOptions().set("bv", "sphere")); },
        "fcl: option bv=sphere: expected one of: OBBRSS, OBB, RSS, AABB, kIOS");
  fails([] { checker_options("fcl", ComponentOptions().set("margin", -1.0)); }, "fcl: option margin=-1");
  const HypercubeWorld cube;
  CheckerOptions with_bv;
  with_bv.bv = BvKind::kAABB;
  fails([&] { make_checker("hypercube", cube, with_bv, "hc"); },
        "problem 'hc': checker hypercube has no option bv (it reads: margin)");
  CheckerOptions no_field;
  no_field.clearance_field = ClearanceFieldMode::kOff;
  fails([&] { make_checker("", cube, no_field, "hc"); }, "has no option clearance_field");
  EXPECT_NO_THROW(make_checker("", cube, checker_options("hypercube", {}), "hc"));
}

// What a caller that names no component gets is declared by one entry.
TEST(Registry, DefaultsAreEntries) {
  int marked = 0;
  for (const NnBackendEntry& e : nn_backends().entries()) marked += e.info.has("default");
  EXPECT_EQ(marked, 1);
  EXPECT_TRUE(nn_backends().at(default_nn_backend()).info.has("default"));
  EXPECT_TRUE(nn_backends().at(default_nn_backend()).info.has("exact"));
  EXPECT_NE(checkers().at(default_checker(false)).make_scene, nullptr);
  EXPECT_NE(checkers().at(default_checker(true)).make_hypercube, nullptr);
  EXPECT_EQ(&connections().default_entry(), &connections().entries().front());
  // "scan" and "self_join" are what bench uses to size the all-pairs runs.
  for (const NnBackendEntry& e : nn_backends().entries())
    EXPECT_TRUE(e.info.has("all_pairs") || !(e.info.has("scan") || e.info.has("self_join"))) << e.info.name;
}

TEST(PlannerRegistry, DescriptorsMatchEntries) {
  std::vector<std::string> names;
  std::apply([&](const auto&... p) { (names.emplace_back(p.name), ...); }, planner_descriptors());
  EXPECT_EQ(names, planners().names());
  for (const PlannerEntry& e : planners().entries()) EXPECT_NE(e.info.has("tree"), e.info.has("batch")) << e.info.name;
  EXPECT_THROW(with_planner("prm", [](auto) { return PlannerResult{}; }), InputError);
  EXPECT_EQ(connection_name(parse_connection("knn")), "knn");
  EXPECT_THROW(parse_connection("all"), InputError);
}

// `nncd list --json` holds every entry of every registry, with its options.
TEST(ListCommand, JsonHasEveryEntry) {
  std::ostringstream out, err;
  ASSERT_EQ(cli::run({"list", "--json"}, out, err), 0) << err.str();
  const auto j = nlohmann::json::parse(out.str());
  const auto names_of = [&](const char* kind) {
    std::vector<std::string> names;
    for (const auto& e : j.at(kind)) names.push_back(e.at("name"));
    return names;
  };
  EXPECT_EQ(names_of("nn_backends"), nn_backends().names());
  EXPECT_EQ(names_of("checkers"), checkers().names());
  EXPECT_EQ(names_of("planners"), planners().names());
  EXPECT_EQ(names_of("connections"), connections().names());
  EXPECT_EQ(names_of("scenarios"), scenario_names());
  const auto& kd = j.at("nn_backends").at(1);
  ASSERT_EQ(kd.at("name"), "kd_tree");
  EXPECT_EQ(kd.at("options").at(0).at("key"), "leaf_size");
  EXPECT_EQ(kd.at("options").at(0).at("default"), "12");
  EXPECT_EQ(kd.at("options").at(0).at("min"), 1);
  std::ostringstream text;
  ASSERT_EQ(cli::run({"list"}, text, err), 0);
  for (const std::string& name : nn_backends().names())
    EXPECT_NE(text.str().find("  " + name + "  "), std::string::npos);
}

}  // namespace
}  // namespace nncd
