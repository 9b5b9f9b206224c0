#pragma once
// A motion-planning problem: a C-space, a start, a goal and the geometry
// that decides validity. Procedural scenarios (scenario.hpp) and OMPL.app
// .cfg files (omplapp_cfg.hpp) both produce one.

#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "nncd/collision/checker.hpp"
#include "nncd/collision/scene.hpp"

namespace nncd {

/// The hypercube scenario's world: a point robot in [0,1]^d and one
/// axis-aligned obstacle [lower, upper]^d centred in it.
struct HypercubeWorld {
  int dimension = 2;
  double lower = 0.25, upper = 0.75;
};

/// Which checker valid(state) runs on a rigid-body scene.
enum class CheckerKind {
  kFcl,     // FCL BVH models of the meshes (surface contact, as OMPL.app)
  kCcdGjk,  // libccd GJK on the convex parts (solids)
  kCcdMpr,  // libccd MPR on the convex parts (solids)
  kBox,     // analytic boxes (solids)
};

struct Problem {
  /// Canonical name: the scenario spec with every key explicit
  /// ("hypercube:d=8,mu=0.25"), or the .cfg path.
  std::string name;
  /// The C-space, in spec syntax ("SE3^2", "R8").
  std::string space;
  /// Box of the translational coordinates of every robot (for R^d: the
  /// whole box), what the typed space is bounded by.
  std::vector<double> lower, upper;
  std::vector<double> start, goal;

  /// Exactly one of these is set.
  std::optional<Scene> scene;
  std::optional<HypercubeWorld> hypercube;

  /// m: triangles of the geometry (the hypercube reports its 2d facets).
  std::size_t triangle_count() const;
  int state_size() const;

  /// The checker of this problem; `kind` applies to rigid-body scenes (the
  /// hypercube has its own analytic checker). Throws InputError when the
  /// scene lacks the representation `kind` needs (no boxes, no convex parts).
  std::unique_ptr<Checker> make_checker(CheckerKind kind = CheckerKind::kFcl, const CheckerOptions& options = {}) const;

  /// Writes the geometry as Wavefront OBJ, robots at the start state, one
  /// object ("o") per body; the hypercube writes its first three axes.
  void write_obj(std::ostream& out) const;
};

/// Parses "fcl", "ccd_gjk", "ccd_mpr", "box"; InputError otherwise.
CheckerKind parse_checker_kind(const std::string& text);
std::string checker_kind_name(CheckerKind kind);

}  // namespace nncd
