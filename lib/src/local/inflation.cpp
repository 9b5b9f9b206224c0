#include "nncd/local/inflation.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>

namespace nncd {

double displacement_per_distance(const Scene& scene, double translation_weight, double rotation_weight,
                                 double power_weight) {
  if (!(translation_weight > 0.0 && rotation_weight > 0.0 && power_weight > 0.0))
    throw std::invalid_argument("displacement_per_distance: weights must be positive");
  double reach = 0.0;
  for (const Geometry& robot : scene.robots) reach = std::max(reach, robot.mesh.radius_about(Vec3::Zero()));
  // SE(2): a turn by theta (= the SO(2) distance) moves a point at radius R
  // by at most R theta; SE(3): by 2 R acos|q1.q2|.
  const double per_rotation = scene.pose == PoseKind::kPlanar ? reach : 2.0 * reach;
  // A power's distance is w times the sum over robots: each robot's own
  // distance is at most the whole divided by w.
  return std::max(1.0 / translation_weight, per_rotation / rotation_weight) / power_weight;
}

double resolution_inflation_margin(const Scene& scene, double fraction, double translation_extent) {
  if (!(fraction > 0.0 && translation_extent >= 0.0))
    throw std::invalid_argument("resolution_inflation_margin: fraction must be positive");
  double reach = 0.0;
  for (const Geometry& robot : scene.robots) reach = std::max(reach, robot.mesh.radius_about(Vec3::Zero()));
  return 0.5 * fraction * (translation_extent + std::numbers::pi * reach);
}

}  // namespace nncd
