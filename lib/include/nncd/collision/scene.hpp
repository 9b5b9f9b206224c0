#pragma once
// A rigid-body scene: robots that move, a world that does not, and the box
// their reference points may occupy. A state is one pose per robot, in
// order, in the layout of the space the scene names:
//   kPlanar:  x, y, theta               (SE(2); the body turns about z, z = 0)
//   kSpatial: x, y, z, qx, qy, qz, qw   (SE(3))
// as OMPL.app maps its SE(2) and SE(3) states onto rigid transforms.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "nncd/collision/geometry.hpp"

namespace nncd {

enum class PoseKind { kPlanar, kSpatial };

struct Scene {
  PoseKind pose = PoseKind::kSpatial;
  /// Each robot in its own frame; the state places that frame.
  std::vector<Geometry> robots;
  /// The fixed world, in world coordinates.
  Geometry obstacles;
  /// Where each robot's reference point may be (x, y, z; z is ignored for
  /// planar scenes). A state outside is invalid, checked before any geometry.
  Eigen::AlignedBox3d bounds{Vec3::Zero(), Vec3::Ones()};
  /// Whether robots are checked against each other (Table 1's O(l^2) term).
  bool robot_robot = true;

  int robot_count() const { return static_cast<int>(robots.size()); }
  /// Doubles per robot pose: 3 (planar) or 7 (spatial).
  int pose_size() const { return pose == PoseKind::kPlanar ? 3 : 7; }
  int state_size() const { return robot_count() * pose_size(); }

  /// The space spec of the scene's C-space with OMPL's default weights:
  /// "SE2" / "SE3" for one robot, "SE2^k" / "SE3^k" for k.
  std::string space_spec() const;

  /// The rigid transform of robot `robot` in `state`. Quaternions are used
  /// as given (states are unit quaternions by contract).
  Eigen::Isometry3d robot_pose(const double* state, int robot) const;

  /// Whether every number of `state` is finite and the reference point of
  /// every robot lies in `bounds` (closed). A NaN or infinite rotation would
  /// place a robot nowhere, and every overlap test would call it free.
  bool within_bounds(const double* state) const;

  /// m: triangles of the world plus those of every robot.
  std::size_t triangle_count() const;

  /// Every body placed at `state` (null: robots at the identity) and the
  /// world, as one mesh, for export.
  TriangleMesh placed_mesh(const double* state) const;
};

}  // namespace nncd
