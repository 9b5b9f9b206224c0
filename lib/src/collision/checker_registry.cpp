// The checker registry: one entry per checker (docs/DESIGN.md, "The registry").
#include "nncd/collision/checker_registry.hpp"

#include "nncd/collision/box_checker.hpp"
#include "nncd/collision/ccd_checker.hpp"
#include "nncd/collision/fcl_checker.hpp"
#include "nncd/core/error.hpp"

namespace nncd {
namespace {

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

}  // namespace

const Registry<CheckerEntry>& checkers() {
  static const Registry<CheckerEntry> registry(
      "checker",
      {
          {{"fcl",
            "FCL's answer as OMPL.app calls it, sooner: clearance field, sphere trees, FCL's own hierarchies",
            {"surfaces", "scene", "needs:meshes"},
            {}},
           make_fcl,
           nullptr},
          {{"box", "analytic oriented boxes, 15-axis separating test", {"solids", "scene", "needs:boxes"}, {}},
           make_box,
           nullptr},
          {{"ccd_gjk", "libccd's GJK on convex parts", {"solids", "scene", "needs:convex_parts"}, {}},
           make_gjk,
           nullptr},
          {{"ccd_mpr", "libccd's MPR on convex parts", {"solids", "scene", "needs:convex_parts"}, {}},
           make_mpr,
           nullptr},
          {{"hypercube", "a point against one closed cube in [0,1]^d, O(d)", {"solids", "hypercube"}, {}},
           nullptr,
           make_hypercube},
      });
  return registry;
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
  const CheckerEntry& entry = checkers().at(name.empty() ? "fcl" : name);
  if (entry.make_scene == nullptr)
    throw InputError("problem '" + std::string(what) + "': checker " + entry.info.name +
                     " does not check a rigid-body scene (expected one of: " + world_checkers(false) + ")");
  const std::string lacks = scene_lacks(entry, scene);
  if (!lacks.empty())
    throw InputError("problem '" + std::string(what) + "': checker " + entry.info.name + " cannot check it: " + lacks);
  return entry.make_scene(scene, options);
}

std::unique_ptr<Checker> make_checker(std::string_view name, const HypercubeWorld& world, const CheckerOptions& options,
                                      std::string_view what) {
  const CheckerEntry& entry = checkers().at(name.empty() ? "hypercube" : name);
  if (entry.make_hypercube == nullptr)
    throw InputError("problem '" + std::string(what) + "': checker " + entry.info.name +
                     " does not check the hypercube (expected: " + world_checkers(true) + ")");
  return entry.make_hypercube(world, options);
}

std::vector<std::string> checkers_for(const Scene& scene) {
  std::vector<std::string> out;
  for (const CheckerEntry& e : checkers().entries())
    if (e.make_scene != nullptr && scene_lacks(e, scene).empty()) out.push_back(e.info.name);
  return out;
}

}  // namespace nncd
