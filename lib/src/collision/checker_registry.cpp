// The checker registry: one entry per checker (docs/DESIGN.md, "The registry").
#include "nncd/collision/checker_registry.hpp"

#include <limits>

#include "nncd/collision/box_checker.hpp"
#include "nncd/collision/ccd_checker.hpp"
#include "nncd/collision/fcl_checker.hpp"
#include "nncd/collision/omplapp_fcl_checker.hpp"
#include "nncd/core/error.hpp"

namespace nncd {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::unique_ptr<Checker> make_fcl(const Scene& s, const CheckerOptions& o) {
  return std::make_unique<FclChecker>(s, o);
}
std::unique_ptr<Checker> make_box(const Scene& s, const CheckerOptions& o) {
  return std::make_unique<BoxChecker>(s, o);
}
std::unique_ptr<Checker> make_gjk(const Scene& s, const CheckerOptions& o) {
  return std::make_unique<CcdChecker>(s, CcdAlgorithm::kGjk, o);
}
std::unique_ptr<Checker> make_mpr(const Scene& s, const CheckerOptions& o) {
  return std::make_unique<CcdChecker>(s, CcdAlgorithm::kMpr, o);
}
std::unique_ptr<Checker> make_omplapp_fcl(const Scene& s, const CheckerOptions&) {
  return std::make_unique<OmplAppFclChecker>(s);
}
std::unique_ptr<Checker> make_hypercube(const HypercubeWorld& w, const CheckerOptions& o) {
  return std::make_unique<HypercubeChecker>(w, o);
}

// Which body of `scene` is not exactly what `exact` asks for, or "".
template <class Exact>
std::string first_inexact(const Scene& scene, Exact exact) {
  if (!exact(scene.obstacles)) return "the world";
  for (int r = 0; r < scene.robot_count(); ++r)
    if (!exact(scene.robots[r])) return "robot " + std::to_string(r);
  return "";
}

// The options every checker takes, and FCL's own (CheckerOptions).
OptionSpec margin_option() {
  return {"margin",
          OptionSpec::Type::kReal,
          "inflate the robots by this distance (local/inflation.hpp)",
          0,
          kInf,
          false,
          {},
          "0"};
}

std::vector<OptionSpec> fcl_options() {
  return {margin_option(),
          {"bv", OptionSpec::Type::kChoice, "bounding volume of every FCL model (OMPL.app: OBBRSS)", 0, 0, false,
           bv_kind_names(), "OBBRSS"},
          {"clearance_field", OptionSpec::Type::kChoice,
           "clear robots far from every obstacle by a distance grid, exact (lazy: built once FCL's traversals "
           "have cost as much; on: at set-up; off: FCL on every check)",
           0, 0, false, clearance_field_mode_names(), "lazy"},
          {"field_cells",
           OptionSpec::Type::kInt,
           "cells of the distance grid along its longest side (0: a twelfth of the smallest robot)",
           0,
           512,
           false,
           {},
           "0"}};
}

}  // namespace

const Registry<CheckerEntry>& checkers() {
  static const Registry<CheckerEntry> registry(
      "checker",
      {
          {{"fcl",
            "FCL's answer as OMPL.app calls it, sooner: clearance field, sphere trees, FCL's own hierarchies",
            {"surfaces", "scene", "needs:meshes"},
            fcl_options()},
           make_fcl,
           nullptr},
          {{"box",
            "analytic oriented boxes, 15-axis separating test",
            {"solids", "scene", "needs:boxes"},
            {margin_option()}},
           make_box,
           nullptr},
          {{"ccd_gjk", "libccd's GJK on convex parts", {"solids", "scene", "needs:convex_parts"}, {margin_option()}},
           make_gjk,
           nullptr},
          {{"ccd_mpr", "libccd's MPR on convex parts", {"solids", "scene", "needs:convex_parts"}, {margin_option()}},
           make_mpr,
           nullptr},
          {{"omplapp_fcl",
            "FCL exactly as OMPL.app calls it (OBBRSS soups, fcl::collide per robot and pair): the paper's stack",
            {"surfaces", "scene", "needs:meshes"},
            {}},
           make_omplapp_fcl,
           nullptr},
          {{"hypercube",
            "a point against one closed cube in [0,1]^d, O(d)",
            {"solids", "hypercube"},
            {margin_option()}},
           nullptr,
           make_hypercube},
      });
  return registry;
}

const std::string& default_checker(bool hypercube) {
  static const auto first = [](bool cube) {
    for (const CheckerEntry& e : checkers().entries())
      if (cube ? e.make_hypercube != nullptr : e.make_scene != nullptr) return e.info.name;
    throw std::logic_error("no checker registered for this world");
  };
  static const std::string scene = first(false), cube = first(true);
  return hypercube ? cube : scene;
}

std::string scene_lacks(const CheckerEntry& entry, const Scene& scene) {
  if (entry.info.has("needs:boxes")) {
    const std::string body = first_inexact(scene, [](const Geometry& g) { return g.boxes_exact; });
    if (!body.empty()) return body + " is not a union of boxes; use fcl or ccd_gjk";
  }
  if (entry.info.has("needs:convex_parts")) {
    const std::string body = first_inexact(scene, [](const Geometry& g) { return g.convex_exact; });
    if (!body.empty()) return body + " is a mesh, not convex parts; use fcl";
  }
  return "";
}

namespace {

// An option set away from its default that `entry` does not read: an error,
// never a silent default.
void require_read(const CheckerEntry& entry, const CheckerOptions& options, std::string_view what) {
  const CheckerOptions defaults;
  const auto require = [&](bool differs, const char* key) {
    if (differs && entry.info.option(key) == nullptr)
      throw InputError("problem '" + std::string(what) + "': checker " + entry.info.name + " has no option " + key +
                       " (it reads: " + entry.info.option_keys() + ")");
  };
  require(options.margin != defaults.margin, "margin");
  require(options.bv != defaults.bv, "bv");
  require(options.clearance_field != defaults.clearance_field, "clearance_field");
  require(options.field_cells != defaults.field_cells, "field_cells");
}

std::string world_checkers(bool hypercube) {
  std::string out;
  for (const CheckerEntry& e : checkers().entries())
    if (hypercube ? e.make_hypercube != nullptr : e.make_scene != nullptr)
      out += (out.empty() ? "" : ", ") + e.info.name;
  return out;
}

}  // namespace

std::unique_ptr<Checker> make_checker(std::string_view name, const Scene& scene, const CheckerOptions& options,
                                      std::string_view what) {
  const CheckerEntry& entry = checkers().at(name.empty() ? default_checker(false) : name);
  if (entry.make_scene == nullptr)
    throw InputError("problem '" + std::string(what) + "': checker " + entry.info.name +
                     " does not check a rigid-body scene (expected one of: " + world_checkers(false) + ")");
  const std::string lacks = scene_lacks(entry, scene);
  if (!lacks.empty())
    throw InputError("problem '" + std::string(what) + "': checker " + entry.info.name + " cannot check it: " + lacks);
  require_read(entry, options, what);
  return entry.make_scene(scene, options);
}

std::unique_ptr<Checker> make_checker(std::string_view name, const HypercubeWorld& world, const CheckerOptions& options,
                                      std::string_view what) {
  const CheckerEntry& entry = checkers().at(name.empty() ? default_checker(true) : name);
  if (entry.make_hypercube == nullptr)
    throw InputError("problem '" + std::string(what) + "': checker " + entry.info.name +
                     " does not check the hypercube (expected: " + world_checkers(true) + ")");
  require_read(entry, options, what);
  return entry.make_hypercube(world, options);
}

CheckerOptions checker_options(std::string_view name, const ComponentOptions& given) {
  const CheckerEntry& entry = checkers().at(name);
  const ResolvedOptions resolved(entry.info, given);
  CheckerOptions options;
  if (entry.info.option("margin") != nullptr) options.margin = resolved.real("margin");
  if (entry.info.option("bv") != nullptr) {
    options.bv = parse_bv_kind(resolved.choice("bv"));
    options.clearance_field = parse_clearance_field_mode(resolved.choice("clearance_field"));
    options.field_cells = static_cast<int>(resolved.integer("field_cells"));
  }
  return options;
}

std::vector<std::string> checkers_for(const Scene& scene) {
  std::vector<std::string> out;
  for (const CheckerEntry& e : checkers().entries())
    if (e.make_scene != nullptr && scene_lacks(e, scene).empty()) out.push_back(e.info.name);
  return out;
}

}  // namespace nncd
