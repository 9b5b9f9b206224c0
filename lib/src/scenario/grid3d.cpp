// The 3D grid (paper Fig. 2a): a cells^3 lattice of cubes, one per unit
// cell, with corridors between them, and two box robots that exchange the
// lattice's opposite corners, translating and rotating (SE(3)^2).
//
// Corridor lines run through the integer lattice points ("nodes"), between
// the cubes, which are centred on the cells' centres. With pitch 1 and the
// cubes' sides in (0.5 +- jitter) and centres moved by up to jitter / 2 per
// axis, every node is at least 0.5 - (0.5 + jitter) / 2 - jitter / 2 =
// 0.25 - jitter >= 0.15 from any cube along each axis, and corridors are at
// least 0.5 - 2 jitter >= 0.3 wide: the robots (0.6 x 0.2 x 0.2) fit in any
// corridor and sit at any node in an axis-aligned pose.

#include <stdexcept>
#include <string>

#include "box_scene_checks.hpp"
#include "nncd/core/error.hpp"
#include "nncd/core/format.hpp"
#include "nncd/core/rng.hpp"
#include "nncd/scenario/scenario.hpp"

namespace nncd {
namespace {

constexpr double kRobotHalf[3] = {0.3, 0.1, 0.1};

}  // namespace

Problem make_grid3d(const Grid3dParams& params) {
  if (params.cells < 1 || params.cells > Grid3dParams::kMaxCells)
    throw InputError("grid3d: cells=" + std::to_string(params.cells) + " is out of range; accepted: 1.." +
                     std::to_string(Grid3dParams::kMaxCells));
  if (!(params.jitter >= 0.0 && params.jitter <= Grid3dParams::kMaxJitter))
    throw InputError("grid3d: jitter=" + format_number(params.jitter) + " is out of range; accepted: [0, " +
                     format_number(Grid3dParams::kMaxJitter) + "]");

  const int n = params.cells;
  Scene scene;
  scene.pose = PoseKind::kSpatial;
  scene.bounds = Eigen::AlignedBox3d(Vec3::Zero(), Vec3::Constant(n));
  Rng rng(params.seed);
  // Cells in x-major order; each draws its side, then its offset per axis.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double half = 0.5 * (0.5 + params.jitter * rng.uniform(-1.0, 1.0));
        Vec3 centre(i + 0.5, j + 0.5, k + 0.5);
        for (int a = 0; a < 3; ++a) centre[a] += 0.5 * params.jitter * rng.uniform(-1.0, 1.0);
        scene.obstacles.add_box(centre - Vec3::Constant(half), centre + Vec3::Constant(half));
      }
  const Vec3 robot_half(kRobotHalf[0], kRobotHalf[1], kRobotHalf[2]);
  for (int r = 0; r < 2; ++r) {
    Geometry robot;
    robot.add_box(-robot_half, robot_half);
    scene.robots.push_back(std::move(robot));
  }

  // Robot 0 from the node (0,0,0) to (n,n,n), robot 1 the other way round,
  // both along x: the diagonal runs through every diagonal cube.
  auto pose = [](double c) { return std::vector<double>{c, c, c, 0.0, 0.0, 0.0, 1.0}; };
  auto join = [](std::vector<double> a, const std::vector<double>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  Problem problem;
  problem.name = "grid3d:cells=" + std::to_string(n) + ",jitter=" + format_number(params.jitter) +
                 ",seed=" + std::to_string(params.seed);
  problem.lower = {0.0, 0.0, 0.0};
  problem.upper = {double(n), double(n), double(n)};
  problem.start = join(pose(0.0), pose(n));
  problem.goal = join(pose(n), pose(0.0));
  detail::require_clear(scene, problem.start, "grid3d: start", 0.01);
  detail::require_clear(scene, problem.goal, "grid3d: goal", 0.01);
  problem.scene = std::move(scene);
  return problem;
}

}  // namespace nncd
