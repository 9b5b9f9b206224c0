#pragma once
// Every collision checker by name: what `--checker`, the OMPL validity
// checker and the benchmarks choose at run time (docs/DESIGN.md, "The
// registry"). An entry builds its checker for a rigid-body Scene, for the
// HypercubeWorld, or both, and says what a scene must hold for it.
//
// Capabilities: "surfaces" (contact of triangles, as FCL and OMPL.app) or
// "solids" (containment is contact); "scene" and/or "hypercube", the worlds
// it checks; "needs:meshes", "needs:convex_parts" or "needs:boxes", the
// representation of every body it reads.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "nncd/collision/checker.hpp"
#include "nncd/collision/hypercube_checker.hpp"
#include "nncd/collision/scene.hpp"
#include "nncd/core/registry.hpp"

namespace nncd {

struct CheckerEntry {
  ComponentInfo info;
  std::unique_ptr<Checker> (*make_scene)(const Scene&, const CheckerOptions&) = nullptr;
  std::unique_ptr<Checker> (*make_hypercube)(const HypercubeWorld&, const CheckerOptions&) = nullptr;
};

/// Every checker, in the order `nncd list` shows them; the first that
/// checks a world is that world's default.
const Registry<CheckerEntry>& checkers();

/// The default checker of a rigid-body scene (false) or of the hypercube.
const std::string& default_checker(bool hypercube);

/// Empty when every body of `scene` has what `entry` reads, else which body
/// lacks it and what to use instead.
std::string scene_lacks(const CheckerEntry& entry, const Scene& scene);

/// The named checker of `scene` (an empty name: the default). Throws
/// InputError, naming `what` (the problem), for an unknown name, a checker
/// of another world, a scene lacking what the checker reads, or an option
/// set that the checker does not read (bv for box, say).
std::unique_ptr<Checker> make_checker(std::string_view name, const Scene& scene, const CheckerOptions& options,
                                      std::string_view what);
std::unique_ptr<Checker> make_checker(std::string_view name, const HypercubeWorld& world, const CheckerOptions& options,
                                      std::string_view what);

/// The named checker's options from `key=value` texts (`--checker-option`),
/// checked against its schema: margin for every checker; bv,
/// clearance_field and field_cells for fcl. InputError names the checker,
/// the key and what was expected.
CheckerOptions checker_options(std::string_view name, const ComponentOptions& given);

/// The names of the checkers that can check `scene` (what it holds allows).
std::vector<std::string> checkers_for(const Scene& scene);

}  // namespace nncd
