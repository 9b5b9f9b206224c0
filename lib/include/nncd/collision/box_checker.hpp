#pragma once
// valid(state) on scenes made of boxes, analytically: each robot box becomes
// an oriented box (OBB) under the robot's pose, the world's boxes are
// axis-aligned in world coordinates. The order is
//   bounds -> each robot's boxes vs the world -> robot vs robot,
// stopping at the first contact.
// Bounds are Scene::within_bounds, and a state with a non-finite
// coordinate (a NaN quaternion, say) is out of bounds too.
//
// Bodies are solids (closed sets): two boxes collide when they share a
// point, so touching is a collision and a robot wholly inside an obstacle is
// in collision (unlike FclChecker, which sees surfaces only).
//
// Narrow phase: the separating-axis test on the 15 axes (3 + 3 face
// normals, 9 edge cross products). Each edge axis L is used as computed,
// without normalising, and its projections are evaluated with triple
// products of the actual axis vectors rather than with the identities of an
// orthonormal frame; so a nearly parallel edge pair (tiny L) gives a
// correctly scaled test and an exactly parallel pair (L = 0) never claims a
// separation. No epsilon fattening: the test is exact up to rounding
// relative to the size of the boxes.
//
// Broad phase: a static AABB tree over the world's boxes; a robot box is
// queried with its exact world AABB (centre +- |R| half extents). Robot
// pairs are skipped when their AABBs (over all their boxes) are apart.
//
// Margin: every robot box's half extents grow by `margin` (a box of
// half extents h + margin holds the Minkowski sum of the box with a ball of
// radius margin). This is CONSERVATIVE, never unsafe: every state closer
// than margin to an obstacle (2 margin to another robot) is invalid, and
// so are some states near box corners that are up to sqrt(3) margin away.
// Use CcdChecker for exact inflation.
//
// Planar scenes (PoseKind::kPlanar) are the same test with rotations about z.
//
// Counters: narrow_phase counts separating-axis tests (robot-world and robot-robot);
// certified_free counts robots cleared against the world by the broad
// phase alone.

#include <memory>
#include <string>

#include "nncd/collision/checker.hpp"
#include "nncd/collision/scene.hpp"

namespace nncd {

class BoxChecker final : public Checker {
 public:
  /// Throws InputError when a robot or the world is not exactly a union of
  /// boxes (Geometry::boxes_exact), when a robot has no box, when a box has
  /// lower > upper, or when the margin is negative or not finite.
  explicit BoxChecker(const Scene& scene, const CheckerOptions& options = {});
  ~BoxChecker() override;
  BoxChecker(const BoxChecker&) = delete;
  BoxChecker& operator=(const BoxChecker&) = delete;

  std::string name() const override { return "box"; }
  int state_size() const override;
  bool valid(const double* state) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nncd
