#pragma once
// The paper's four scenarios (Sec. 4, Fig. 2), procedural and seeded: a
// scenario is named by a spec
//
//   spec := name [':' key '=' value (',' key '=' value)*]
//
// e.g. "hypercube:d=8,mu=0.25", "grid3d:cells=4", "cubicles:robots=2",
// "random_polygons:polygons=20,robots=8,seed=3". Keys left out take their
// defaults. Problem::name is the canonical spec, every key explicit, so that
// make_scenario(problem.name) rebuilds the very same problem; the same seed
// gives the same geometry, start and goal on every platform (nncd::Rng).
//
// Every scenario's start and goal are collision free (robots apart, clear of
// every obstacle in any checker's sense) and, but for degenerate settings
// (an empty map, mu = 0), the straight line between them is not.
//
//   hypercube        point robot in [0,1]^d, centred cube obstacle of measure
//                    mu (side mu^(1/d)), from (0,...,0) to (1,...,1); R<d>.
//   grid3d           two box robots (SE(3)^2) exchanging opposite corners of
//                    a cells^3 lattice of cubes with corridors between them.
//   random_polygons  k planar robots (SE(2)^k) swapping antipodal places on a
//                    ring among random convex polygons (prisms), added one by
//                    one: polygons = j is a prefix of polygons = j + 1.
//   cubicles         an office floor of six sections (walls, doorways,
//                    cubicle partitions, desks) with l L-shaped robots
//                    (SE(3)^l, d = 6l), each crossing its own section
//                    (sections=1: bounded by it), at any scale.
//
// Geometry is in metres-like units; each robot's reference point is its
// frame origin and Scene::bounds is where reference points may go.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "nncd/core/registry.hpp"
#include "nncd/scenario/problem.hpp"

namespace nncd {

struct HypercubeParams {
  static constexpr int kMaxDimension = 64;
  int d = 2;         // 1..kMaxDimension
  double mu = 0.25;  // obstacle measure, [0, 1); 0: no obstacle
};

struct Grid3dParams {
  static constexpr int kMaxCells = 16;
  static constexpr double kMaxJitter = 0.1;
  int cells = 4;         // cubes per axis, 1..kMaxCells; m = 12 cells^3 + 24
  double jitter = 0.05;  // [0, kMaxJitter]: cube sides in (0.5 +- jitter) pitch,
                         // centres moved by up to jitter/2 pitch per axis
  std::uint64_t seed = 1;
};

struct RandomPolygonsParams {
  static constexpr int kMaxPolygons = 75;
  static constexpr int kMaxRobots = 16;
  int polygons = 50;  // 0..kMaxPolygons; 50: m = 1276 at seed 1 (the paper sweeps m up to 1476)
  int robots = 8;     // 1..kMaxRobots
  std::uint64_t seed = 1;
};

struct CubiclesParams {
  static constexpr int kMaxRobots = 6;
  static constexpr double kMinScale = 1e-3, kMaxScale = 1e3;
  int robots = 2;         // 1..kMaxRobots, one per section
  bool furniture = true;  // false: the walls and doorways only (no partitions, beams, desks)
  bool sections = false;  // true: robot i bounded by its own section (the paper's set-up), else the floor
  double scale = 1.0;     // units per metre, [kMinScale, kMaxScale]; 25: OMPL.app's cubicles scale
};

/// Each builder validates its parameters (InputError naming the key, its
/// value and the accepted range).
Problem make_hypercube(const HypercubeParams& params);
Problem make_grid3d(const Grid3dParams& params);
Problem make_random_polygons(const RandomPolygonsParams& params);
Problem make_cubicles(const CubiclesParams& params);

/// Parses `spec` and builds the scenario. Unknown names, unknown or
/// repeated keys, malformed or out-of-range values throw InputError with a
/// one-line message naming the offending part and what is accepted.
Problem make_scenario(std::string_view spec);

/// "hypercube", "grid3d", "random_polygons", "cubicles".
std::vector<std::string> scenario_names();

/// One line per scenario: its name, what it is, its keys with range and
/// default; for --help texts.
std::string scenario_help();

/// The scenario table as registry entries (name, summary, keys with their
/// accepted range and default), for `nncd list`.
std::vector<ComponentInfo> scenario_infos();

}  // namespace nncd
