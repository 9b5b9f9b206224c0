// The start-cut grid of the FCL checker's traversal (lib/src/collision/
// cut_grid.hpp, private to the collision area, tested here white-box): on
// made-up hierarchies, the cut it starts from is FCL's (the topmost world
// nodes smaller than the robot's root, one above every leaf), and a cell
// lists every cut node whose box a robot root sphere centred in it can
// reach, and no other node. End to end, its answers are FCL's: test_fcl_checker.cpp and
// test_ompl_collision.cpp on the mesh problems of data/.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "cut_grid.hpp"
#include "nncd/core/rng.hpp"

namespace nncd::detail {
namespace {

// A hierarchy over `leaves` random small boxes in [0, 10]^3 (turned, some
// flat, some long), built top down by median splits along the widest axis,
// numbered as FCL numbers its nodes (root 0, children first_child and
// first_child + 1). A node's sphere holds its children's; an inner node's
// box is a cube about the sphere's centre; a node's size (FCL's descent key)
// is its box's extent squared.
ObbHierarchy random_world(int leaves, Rng& rng) {
  struct Item {
    Vec3 centre;
    Eigen::Matrix3d axis;
    Vec3 extent;
    int triangle;
  };
  std::vector<Item> items;
  for (int i = 0; i < leaves; ++i) {
    // Turned boxes, every third one flat (a triangle's box), some long.
    const Eigen::Matrix3d axis =
        Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized().toRotationMatrix();
    Vec3 extent(rng.uniform(0.01, 0.3), rng.uniform(0.01, 0.3), rng.uniform(0.01, 0.3));
    if (i % 3 == 0) extent[2] = 0.0;
    if (i % 7 == 0) extent[0] = 1.5;
    items.push_back({Vec3(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(0, 10)), axis, extent, i});
  }
  ObbHierarchy h;
  h.triangles.resize(static_cast<std::size_t>(leaves));
  h.spheres.resize(static_cast<std::size_t>(2 * leaves - 1));
  h.boxes.resize(h.spheres.size());
  int next = 1;
  // (node, first item, end item), built after its children.
  auto build = [&](auto&& self, int node, int lo, int hi) -> void {
    ObbHierarchy::Box& box = h.boxes[static_cast<std::size_t>(node)];
    ObbHierarchy::Sphere& sphere = h.spheres[static_cast<std::size_t>(node)];
    if (hi - lo == 1) {
      sphere = {items[lo].centre, items[lo].extent.norm()};
      box.first_child = -(items[lo].triangle + 1);
      box.axis = items[lo].axis;
      box.extent = items[lo].extent;
      box.size = box.extent.squaredNorm();
      return;
    }
    {
      Eigen::AlignedBox3d extent;
      for (int i = lo; i < hi; ++i) extent.extend(items[i].centre);
      int axis = 0;
      extent.sizes().maxCoeff(&axis);
      const int mid = (lo + hi) / 2;
      std::nth_element(items.begin() + lo, items.begin() + mid, items.begin() + hi,
                       [&](const Item& x, const Item& y) { return x.centre[axis] < y.centre[axis]; });
      const int child = next;
      next += 2;
      box.first_child = child;
      self(self, child, lo, mid);
      self(self, child + 1, mid, hi);
      const auto& l = h.spheres[static_cast<std::size_t>(child)];
      const auto& r = h.spheres[static_cast<std::size_t>(child + 1)];
      sphere.centre = 0.5 * (l.centre + r.centre);
      sphere.radius =
          std::max((l.centre - sphere.centre).norm() + l.radius, (r.centre - sphere.centre).norm() + r.radius);
    }
    box.size = sphere.radius * sphere.radius;
    box.extent = Vec3::Constant(sphere.radius / std::sqrt(3.0));
    box.axis.setIdentity();
  };
  build(build, 0, 0, leaves);
  return h;
}

// A robot that is its root alone, of the given radius.
ObbHierarchy robot_of_radius(double radius) {
  ObbHierarchy h;
  h.spheres.push_back({Vec3(0.3, -0.2, 0.1), radius});
  ObbHierarchy::Box box;
  box.axis.setIdentity();
  box.extent = Vec3::Constant(radius / std::sqrt(3.0));
  box.size = radius * radius;
  box.first_child = -1;
  h.boxes.push_back(box);
  h.triangles.resize(1);
  return h;
}

// The start cut as FCL's rule makes it, found independently: walking down
// from the root, the first node on every path that is a leaf or smaller
// than the robot's root.
std::set<int> expected_cut(const ObbHierarchy& robot, const ObbHierarchy& world) {
  std::set<int> cut;
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    const auto& box = world.boxes[static_cast<std::size_t>(n)];
    if (box.leaf() || box.size < robot.boxes[0].size) {
      cut.insert(n);
    } else {
      stack.push_back(box.first_child);
      stack.push_back(box.first_child + 1);
    }
  }
  return cut;
}

TEST(CutGrid, ListsEveryStartCutNodeWhoseBoxTheRootSphereCanReachAndNothingElse) {
  Rng rng(5);
  for (double radius : {0.3, 0.8, 2.0}) {
    SCOPED_TRACE(radius);
    const ObbHierarchy world = random_world(3000, rng);
    const ObbHierarchy robot = robot_of_radius(radius);
    const std::set<int> cut = expected_cut(robot, world);
    ASSERT_GE(cut.size(), 64u);
    const std::optional<CutGrid> grid = CutGrid::build(robot, world, 1e-9);
    ASSERT_TRUE(grid.has_value());
    EXPECT_EQ(grid->cut_size(), cut.size());
    EXPECT_GT(grid->bytes(), 0u);
    int reached = 0, empty = 0;
    for (int q = 0; q < 6000; ++q) {
      // Centres over the world and beyond it, some far outside.
      const Vec3 p(rng.uniform(-4, 14), rng.uniform(-4, 14), rng.uniform(-4, 14));
      const std::span<const int> listed = grid->nodes(grid->cell(p));
      const std::set<int> in_list(listed.begin(), listed.end());
      ASSERT_EQ(in_list.size(), listed.size()) << "a node listed twice";
      for (int n : listed) ASSERT_TRUE(cut.count(n)) << "node " << n << " is not on the start cut";
      bool any = false;
      for (int n : cut) {
        const auto& box = world.boxes[static_cast<std::size_t>(n)];
        const Vec3 local = box.axis.transpose() * (p - world.spheres[static_cast<std::size_t>(n)].centre);
        if ((local.cwiseAbs() - box.extent).cwiseMax(0.0).norm() <= radius) {
          any = true;
          ASSERT_TRUE(in_list.count(n)) << "node " << n << " is in reach of (" << p.transpose() << ") but not listed";
        }
      }
      reached += any;
      empty += listed.empty();
    }
    // Both cases met: centres near the world and centres beyond its reach.
    EXPECT_GT(reached, 600);
    EXPECT_GT(empty, 600);
  }
}

TEST(CutGrid, NoGridWhereTheWalkItSavesIsShort) {
  Rng rng(6);
  // A small world, or a robot as large as the world: the cut is a handful
  // of nodes near the root.
  EXPECT_FALSE(CutGrid::build(robot_of_radius(0.5), random_world(40, rng), 1e-9).has_value());
  EXPECT_FALSE(CutGrid::build(robot_of_radius(30.0), random_world(3000, rng), 1e-9).has_value());
}

TEST(CutGrid, NaNAndFarCentresListNothing) {
  Rng rng(7);
  const ObbHierarchy world = random_world(2000, rng);
  const std::optional<CutGrid> grid = CutGrid::build(robot_of_radius(0.5), world, 1e-9);
  ASSERT_TRUE(grid.has_value());
  EXPECT_EQ(grid->cell(Vec3(std::nan(""), 5, 5)), -1);
  EXPECT_EQ(grid->cell(Vec3(5, 5, 1e300)), -1);
  EXPECT_EQ(grid->cell(Vec3(-1e300, 5, 5)), -1);
  EXPECT_TRUE(grid->nodes(-1).empty());
  EXPECT_FALSE(grid->nodes(grid->cell(Vec3(5, 5, 5))).empty());
}

}  // namespace
}  // namespace nncd::detail
