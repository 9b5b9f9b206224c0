#pragma once
// A rigid body (a robot, or the fixed world) in every representation a
// checker may use. The mesh is always there: FCL checks it, `nncd scene`
// exports it, m counts its triangles. Procedural scenes whose bodies are
// exactly unions of boxes or of convex polytopes also say so, for the
// analytic box checker and the libccd checker, which treat them as solids.

#include <vector>

#include "nncd/collision/mesh.hpp"

namespace nncd {

/// An axis-aligned box of the body's own frame.
struct Box {
  Vec3 lower = Vec3::Zero();
  Vec3 upper = Vec3::Zero();
};

/// The convex hull of `points`, in the body's own frame.
struct ConvexPart {
  std::vector<Vec3> points;
};

struct Geometry {
  TriangleMesh mesh;
  /// Boxes and hulls added so far. The body is exactly their union while
  /// boxes_exact (convex_exact) holds: add_mesh() clears both, a non-box
  /// convex prism clears boxes_exact.
  std::vector<Box> boxes;
  std::vector<ConvexPart> convex_parts;
  bool boxes_exact = true;
  bool convex_exact = true;

  /// An arbitrary mesh: only mesh checkers can see it.
  void add_mesh(const TriangleMesh& part, const Eigen::Isometry3d& pose = Eigen::Isometry3d::Identity());
  /// Adds a box to all three representations.
  void add_box(const Vec3& lower, const Vec3& upper);
  /// Adds a prism over a convex polygon (mesh and hull; a box too when the
  /// polygon is an axis-aligned rectangle).
  void add_convex_prism(const std::vector<Eigen::Vector2d>& polygon, double z0, double z1);

  /// Moves every representation by `offset`.
  void translate(const Vec3& offset);
};

}  // namespace nncd
