#pragma once
// Hand-made rigid-body scenes for the checker tests, and random poses over
// them. Seeds are fixed; every scene has both free and colliding poses.

#include <cmath>
#include <numbers>
#include <vector>

#include "nncd/collision/scene.hpp"
#include "nncd/core/rng.hpp"

namespace nncd::test {

/// A closed, non-convex mesh: a star-shaped blob of `n` x `n` quads over the
/// sphere with radii drawn in [0.5 r, r].
inline TriangleMesh blob_mesh(Rng& rng, double r, int n = 6) {
  TriangleMesh mesh;
  const int rings = n, segments = 2 * n;
  std::vector<std::vector<std::uint32_t>> id(rings + 1, std::vector<std::uint32_t>(segments));
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double phi = std::numbers::pi * i / rings, theta = 2.0 * std::numbers::pi * j / segments;
      const double rad = (i == 0 || i == rings) ? 0.75 * r : rng.uniform(0.5 * r, r);
      if ((i == 0 || i == rings) && j > 0) {
        id[i][j] = id[i][0];
        continue;
      }
      id[i][j] = static_cast<std::uint32_t>(mesh.vertices.size());
      mesh.vertices.emplace_back(rad * std::sin(phi) * std::cos(theta), rad * std::sin(phi) * std::sin(theta),
                                 rad * std::cos(phi));
    }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const int k = (j + 1) % segments;
      if (i > 0) mesh.triangles.push_back({id[i][j], id[i + 1][j], id[i][k]});
      if (i + 1 < rings) mesh.triangles.push_back({id[i][k], id[i + 1][j], id[i + 1][k]});
    }
  return mesh;
}

/// Spatial: `robots` robots (a box, an L of two boxes, a blob, ...) among
/// `obstacles` random boxes and blobs in [0, 10]^3.
inline Scene spatial_scene(int robots, int obstacles, std::uint64_t seed) {
  Rng rng(seed);
  Scene scene;
  scene.pose = PoseKind::kSpatial;
  scene.bounds = Eigen::AlignedBox3d(Vec3::Zero(), Vec3::Constant(10.0));
  for (int i = 0; i < obstacles; ++i) {
    const Vec3 c(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 10));
    if (i % 3 == 2) {
      scene.obstacles.add_mesh(blob_mesh(rng, rng.uniform(0.5, 1.5)), Eigen::Isometry3d(Eigen::Translation3d(c)));
    } else {
      const Vec3 half(rng.uniform(0.2, 1.5), rng.uniform(0.2, 1.5), rng.uniform(0.2, 1.5));
      scene.obstacles.add_box(c - half, c + half);
    }
  }
  for (int r = 0; r < robots; ++r) {
    Geometry robot;
    switch (r % 3) {
      case 0:
        robot.add_box(Vec3(-0.6, -0.3, -0.2), Vec3(0.6, 0.3, 0.2));
        break;
      case 1:
        robot.add_box(Vec3(-0.5, -0.1, -0.1), Vec3(0.5, 0.1, 0.1));
        robot.add_box(Vec3(-0.5, 0.1, -0.1), Vec3(-0.3, 0.8, 0.1));
        break;
      default:
        robot.add_mesh(blob_mesh(rng, 0.6));
        break;
    }
    scene.robots.push_back(std::move(robot));
  }
  return scene;
}

/// Planar: robots are prisms (z in [-0.2, 0.2]) among prisms (z in [-1, 1])
/// over random convex polygons in [0, 10]^2.
inline Scene planar_scene(int robots, int obstacles, std::uint64_t seed) {
  Rng rng(seed);
  Scene scene;
  scene.pose = PoseKind::kPlanar;
  scene.bounds = Eigen::AlignedBox3d(Vec3(0, 0, 0), Vec3(10, 10, 0));
  for (int i = 0; i < obstacles; ++i) {
    const Eigen::Vector2d c(rng.uniform(0, 10), rng.uniform(0, 10));
    std::vector<Eigen::Vector2d> poly;
    const int k = 3 + static_cast<int>(rng.below(5));
    const double r = rng.uniform(0.3, 1.2);
    for (int j = 0; j < k; ++j) {
      const double a = 2.0 * std::numbers::pi * (j + rng.uniform(0.1, 0.9)) / k;
      poly.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
    }
    scene.obstacles.add_convex_prism(poly, -1.0, 1.0);
  }
  for (int r = 0; r < robots; ++r) {
    Geometry robot;
    if (r % 2 == 0) {
      robot.add_convex_prism({{-0.4, -0.2}, {0.4, -0.2}, {0.4, 0.2}, {-0.4, 0.2}}, -0.2, 0.2);
    } else {
      robot.add_convex_prism({{-0.3, -0.3}, {0.5, 0.0}, {-0.3, 0.3}}, -0.2, 0.2);
    }
    scene.robots.push_back(std::move(robot));
  }
  return scene;
}

/// A uniform random pose for every robot; `outside` of them (in [0, 1])
/// have their first robot's position pushed just outside the bounds.
inline std::vector<double> random_poses(const Scene& scene, int count, std::uint64_t seed, double outside = 0.02) {
  Rng rng(seed);
  const int n = scene.state_size();
  std::vector<double> states(static_cast<std::size_t>(count) * n);
  for (int c = 0; c < count; ++c) {
    double* s = states.data() + static_cast<std::size_t>(c) * n;
    for (int r = 0; r < scene.robot_count(); ++r) {
      double* p = s + r * scene.pose_size();
      for (int a = 0; a < (scene.pose == PoseKind::kPlanar ? 2 : 3); ++a)
        p[a] = rng.uniform(scene.bounds.min()[a], scene.bounds.max()[a]);
      if (scene.pose == PoseKind::kPlanar) {
        p[2] = rng.uniform(-std::numbers::pi, std::numbers::pi);
      } else {
        const Eigen::Vector4d q = Eigen::Vector4d(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized();
        for (int k = 0; k < 4; ++k) p[3 + k] = q[k];
      }
    }
    if (rng.uniform01() < outside) s[0] = scene.bounds.max()[0] + 1e-9;
  }
  return states;
}

}  // namespace nncd::test
