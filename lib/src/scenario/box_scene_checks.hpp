#pragma once
// Private to nncd_scenario: the independent check that a box scenario's
// start and goal are free, by the robots' and obstacles' boxes alone (no
// checker). A failure is a bug in the scenario, not bad input.

#include <stdexcept>
#include <string>
#include <vector>

#include "nncd/collision/scene.hpp"

namespace nncd::detail {

/// The world AABB of box `b` of a body at `pose`: exact for the
/// axis-aligned poses scenarios start and end in, a superset otherwise.
inline Eigen::AlignedBox3d placed_box(const Box& b, const Eigen::Isometry3d& pose) {
  Eigen::AlignedBox3d out;
  for (int i = 0; i < 8; ++i)
    out.extend(pose * Vec3(i & 1 ? b.upper.x() : b.lower.x(), i & 2 ? b.upper.y() : b.lower.y(),
                           i & 4 ? b.upper.z() : b.lower.z()));
  return out;
}

inline bool apart(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b, double clearance) {
  for (int i = 0; i < 3; ++i)
    if (a.min()[i] > b.max()[i] + clearance || b.min()[i] > a.max()[i] + clearance) return true;
  return false;
}

/// Throws std::logic_error unless every robot box at `state` is `clearance`
/// away from every obstacle box and from every other robot's boxes.
inline void require_clear(const Scene& scene, const std::vector<double>& state, const std::string& what,
                          double clearance) {
  if (!scene.within_bounds(state.data())) throw std::logic_error(what + " out of bounds");
  for (int r = 0; r < scene.robot_count(); ++r) {
    const Eigen::Isometry3d pose = scene.robot_pose(state.data(), r);
    for (const Box& b : scene.robots[r].boxes) {
      const Eigen::AlignedBox3d placed = placed_box(b, pose);
      for (const Box& o : scene.obstacles.boxes)
        if (!apart(placed, Eigen::AlignedBox3d(o.lower, o.upper), clearance))
          throw std::logic_error(what + " of robot " + std::to_string(r) + " collides");
      for (int q = r + 1; q < scene.robot_count(); ++q)
        for (const Box& c : scene.robots[q].boxes)
          if (!apart(placed, placed_box(c, scene.robot_pose(state.data(), q)), clearance))
            throw std::logic_error(what + ": robots collide");
    }
  }
}

}  // namespace nncd::detail
