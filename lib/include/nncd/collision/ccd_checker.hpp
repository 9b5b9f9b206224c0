#pragma once
// valid(state) on convex solids with libccd: every robot and the world are
// unions of convex hulls (Geometry::convex_parts), checked by GJK or MPR in
// the order
//   bounds -> each robot's parts vs the world's parts -> robot vs robot,
// stopping at the first contact.
// Bounds are Scene::within_bounds, and a state with a non-finite
// coordinate (a NaN quaternion, say) is out of bounds too.
//
// Bodies are solids: two hulls collide when they intersect, so a robot
// wholly inside an obstacle is in collision (unlike FclChecker, which sees
// surfaces only). GJK and MPR decide contact up to a tolerance: states
// within about 1e-8 of contact may go either way (GJK, whose touching test
// is |x|^2 < DBL_EPSILON, leans to "contact"). MPR runs with a boundary
// tolerance of 1e-12: libccd's default, 1e-4, lets shallow penetrations
// pass as free.
//
// Broad phase: a static AABB tree over the world AABBs of the world's parts.
// Each call transforms every robot's hull points into preallocated scratch
// (they are the support points of the narrow phase), takes each part's AABB
// from them, and queries the tree; only parts whose boxes overlap reach
// GJK/MPR, so the cost grows with log m plus the parts actually near the
// robot. Robot pairs are skipped when their AABBs are apart, part pairs
// likewise. valid() allocates nothing.
//
// Margin (inflation) is exact: each robot hull is replaced by its Minkowski
// sum with a closed ball of radius margin (the support point moves by
// margin along the query direction), so a robot within distance <= margin
// of an obstacle is in collision, and two robots within 2 margin (both are
// inflated). The broad-phase boxes grow by margin too.
//
// Counters: narrow_phase counts GJK / MPR calls (robot-world and robot-robot);
// certified_free counts robots cleared against the world by the broad
// phase alone.

#include <memory>
#include <string>

#include "nncd/collision/checker.hpp"
#include "nncd/collision/scene.hpp"

namespace nncd {

enum class CcdAlgorithm { kGjk, kMpr };

class CcdChecker final : public Checker {
 public:
  /// Throws InputError when a robot or the world is not exactly a union of
  /// convex parts (Geometry::convex_exact), when a robot has no part, when
  /// a part has no point, or when the margin is negative or not finite.
  CcdChecker(const Scene& scene, CcdAlgorithm algorithm, const CheckerOptions& options = {});
  ~CcdChecker() override;
  CcdChecker(const CcdChecker&) = delete;
  CcdChecker& operator=(const CcdChecker&) = delete;

  /// "ccd_gjk" or "ccd_mpr".
  std::string name() const override;
  int state_size() const override;
  bool valid(const double* state) override;
  /// Per-robot margins are exact too: each robot's hulls grow by its own.
  bool takes_robot_margins() const override { return true; }
  void set_robot_margins(const double* margins) override;

  CcdAlgorithm algorithm() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nncd
