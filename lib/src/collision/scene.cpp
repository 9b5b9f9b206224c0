#include "nncd/collision/scene.hpp"

#include <cmath>

namespace nncd {

std::string Scene::space_spec() const {
  const char* base = pose == PoseKind::kPlanar ? "SE2" : "SE3";
  if (robot_count() <= 1) return base;
  return std::string(base).append(1, '^').append(std::to_string(robot_count()));
}

Eigen::Isometry3d Scene::robot_pose(const double* state, int robot) const {
  const double* p = state + robot * pose_size();
  Eigen::Isometry3d tf = Eigen::Isometry3d::Identity();
  if (pose == PoseKind::kPlanar) {
    tf.linear() = Eigen::AngleAxisd(p[2], Vec3::UnitZ()).toRotationMatrix();
    tf.translation() = Vec3(p[0], p[1], 0.0);
  } else {
    // Eigen's constructor takes (w, x, y, z); states store x, y, z, w.
    tf.linear() = Eigen::Quaterniond(p[6], p[3], p[4], p[5]).toRotationMatrix();
    tf.translation() = Vec3(p[0], p[1], p[2]);
  }
  return tf;
}

bool Scene::within_bounds(const double* state) const {
  bool finite = true;
  for (int i = 0; i < state_size(); ++i) finite &= std::isfinite(state[i]);
  if (!finite) return false;
  const int axes = pose == PoseKind::kPlanar ? 2 : 3;
  for (int r = 0; r < robot_count(); ++r) {
    const double* p = state + r * pose_size();
    for (int i = 0; i < axes; ++i)
      if (!(p[i] >= bounds.min()[i] && p[i] <= bounds.max()[i])) return false;  // NaN is out
  }
  return true;
}

std::size_t Scene::triangle_count() const {
  std::size_t m = obstacles.mesh.triangle_count();
  for (const Geometry& r : robots) m += r.mesh.triangle_count();
  return m;
}

TriangleMesh Scene::placed_mesh(const double* state) const {
  TriangleMesh out = obstacles.mesh;
  for (int r = 0; r < robot_count(); ++r)
    out.append(robots[r].mesh, state ? robot_pose(state, r) : Eigen::Isometry3d::Identity());
  return out;
}

}  // namespace nncd
