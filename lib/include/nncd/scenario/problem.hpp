#pragma once
// A motion-planning problem: a C-space, a start, a goal and the geometry
// that decides validity. Procedural scenarios (scenario.hpp) and OMPL.app
// .cfg files (omplapp_cfg.hpp) both produce one.

#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "nncd/collision/checker.hpp"
#include "nncd/collision/hypercube_checker.hpp"
#include "nncd/collision/scene.hpp"

namespace nncd {

struct Problem {
  /// Canonical name: the scenario spec with every key explicit
  /// ("hypercube:d=8,mu=0.25"), or the .cfg path.
  std::string name;
  /// Box of the translational coordinates of every robot (for R^d: the
  /// whole box), what the typed space is bounded by.
  std::vector<double> lower, upper;
  /// Robot i's own box, inside lower/upper (its section of the world: the
  /// paper's multi-robot set-up), one per robot; empty: every robot is
  /// bounded by lower/upper. Robot i's factor of the C-space samples and
  /// measures its own box.
  struct Box {
    std::vector<double> lower, upper;
  };
  std::vector<Box> robot_bounds;
  /// Robot i's box: robot_bounds[i], or lower/upper when that is empty.
  Box robot_box(int robot) const;
  std::vector<double> start, goal;

  /// Exactly one of these is set.
  std::optional<Scene> scene;
  std::optional<HypercubeWorld> hypercube;

  /// m: triangles of the geometry (the hypercube reports its 2d facets).
  std::size_t triangle_count() const;
  int state_size() const;
  /// The C-space, in spec syntax ("SE3^2", "R8"), from the world alone:
  /// R<d> for the hypercube, the scene's SE(2)/SE(3) power (Scene::space_spec).
  std::string space() const;

  /// The named checker of this problem (collision/checker_registry.hpp; empty:
  /// default_checker()). Throws InputError for a checker of another world
  /// (box on the hypercube) or one the scene lacks the representation for.
  std::unique_ptr<Checker> make_checker(std::string_view checker = {}, const CheckerOptions& options = {}) const;
  /// fcl for rigid-body scenes, hypercube for the hypercube.
  std::string default_checker() const;

  /// Writes the geometry as Wavefront OBJ, robots at the start state, one
  /// object ("o") per body; the hypercube writes its first three axes.
  void write_obj(std::ostream& out) const;
};

}  // namespace nncd
