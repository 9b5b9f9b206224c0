#pragma once
// A tree of spheres that covers a body's surface, for the clearance test:
// the root holds the whole body, each node's children hold the parts of the
// surface in the octants of the node's box. A node is cleared when its
// sphere is apart from the world; a leaf that is not cleared sends the
// body to the exact narrow phase.

#include <cstdint>
#include <vector>

#include "nncd/collision/mesh.hpp"

namespace nncd {

struct SphereNode {
  Vec3 centre = Vec3::Zero();  // in the body frame
  double radius = 0.0;
  std::uint32_t first_child = 0;  // children are contiguous
  std::uint32_t child_count = 0;  // 0: a leaf
  /// Whether a point of the surface lies in the sphere. A node's sphere
  /// covers its part of the surface but may also hold empty corners of the
  /// body's box; only a node with a surface point can stand for the
  /// surface's side of the world.
  bool touches_surface = false;
};

class SphereTree {
 public:
  SphereTree() = default;
  /// Splits down to `depth` levels below the root (a node holding no
  /// triangle is dropped). Every point of every triangle is inside the
  /// sphere of the root and of at least one leaf under any node holding it.
  SphereTree(const TriangleMesh& body, int depth);

  bool empty() const { return nodes_.empty(); }
  const SphereNode& root() const { return nodes_.front(); }
  const SphereNode& node(std::uint32_t i) const { return nodes_[i]; }
  std::size_t size() const { return nodes_.size(); }
  int depth() const { return depth_; }

 private:
  std::vector<SphereNode> nodes_;
  int depth_ = 0;
};

}  // namespace nncd
