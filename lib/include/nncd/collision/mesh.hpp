#pragma once
// A triangle mesh: the one geometry every checker, loader and exporter
// shares. Indexed (vertices shared between triangles) or a soup (three fresh
// vertices per triangle, as OMPL.app builds its FCL models); FCL sees the
// same triangles either way.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace nncd {

using Vec3 = Eigen::Vector3d;

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  std::size_t triangle_count() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }

  /// Appends `other`, every vertex mapped through `pose`.
  void append(const TriangleMesh& other, const Eigen::Isometry3d& pose = Eigen::Isometry3d::Identity());

  /// Appends the 12 triangles of the box [lower, upper], outward normals.
  void append_box(const Vec3& lower, const Vec3& upper);

  /// Mean of the vertices (OMPL.app's robot centre); zero for an empty mesh.
  Vec3 vertex_average() const;

  /// Smallest axis-aligned box holding every vertex referenced by a triangle.
  Eigen::AlignedBox3d bounding_box() const;

  /// Largest distance from `centre` to a vertex: the radius of a sphere about
  /// `centre` that holds the whole mesh.
  double radius_about(const Vec3& centre) const;

  /// Moves every vertex by `offset`.
  void translate(const Vec3& offset);
};

/// The box [lower, upper] as a mesh of 12 triangles.
TriangleMesh box_mesh(const Vec3& lower, const Vec3& upper);

/// A right prism over a simple planar polygon (counter-clockwise or not,
/// convex or not; vertices in order, no repeated first vertex), from z0 to z1:
/// caps triangulated by ear clipping, two triangles per side. Throws
/// std::invalid_argument for fewer than 3 vertices or zero area.
TriangleMesh prism_mesh(const std::vector<Eigen::Vector2d>& polygon, double z0, double z1);

}  // namespace nncd
