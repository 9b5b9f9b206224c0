#pragma once
// Private to nncd_collision: FCL's oriented-box hierarchy of a mesh, copied
// flat for the collider (obb_collider.hpp) and the start-cut grid
// (cut_grid.hpp).

#include <array>
#include <vector>

#include <Eigen/Core>

#include "nncd/collision/mesh.hpp"

namespace nncd::detail {

/// A bounding-volume hierarchy of oriented boxes, copied from an FCL BVHModel
/// (fcl_checker.cpp builds it; node 0 is the root, as in FCL). Stored as two
/// arrays by node: the bounding spheres, which every pair a traversal meets
/// reads (32 bytes a node, two to a cache line), and the boxes with the
/// tree's links, which only pairs whose spheres overlap read. On a world of
/// 40,000 triangles the hierarchy is megabytes; the sphere tests that settle
/// most pairs then touch a third of the memory one record a node would.
struct ObbHierarchy {
  struct Sphere {         // about the box's centre, holding the box
    Vec3 centre;          // FCL's To
    double radius = 0.0;  // extent.norm()
  };
  struct Box {
    Eigen::Matrix3d axis;  // columns: the box's axes, in the model frame
    Vec3 extent;           // half sizes along the axes
    double size = 0.0;     // FCL's OBB::size(): extent.squaredNorm(), the descent rule
    int first_child = 0;   // FCL's encoding: >= 0 children first_child, first_child + 1; < 0 leaf of -(t + 1)
    bool leaf() const { return first_child < 0; }
    int triangle() const { return -(first_child + 1); }
  };
  std::vector<Sphere> spheres;                 // by node
  std::vector<Box> boxes;                      // by node
  std::vector<std::array<Vec3, 3>> triangles;  // by FCL's primitive id, model frame
  double scale = 1.0;                          // largest coordinate magnitude, for tolerances
};

}  // namespace nncd::detail
