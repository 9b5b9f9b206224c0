#pragma once
// valid(state) on FCL: each robot and the world are BVH models (OBBRSS by
// default, as OMPL.app builds them), checked in the order
//   bounds -> robot vs world -> robot vs robot,
// stopping at the first contact. Contact is between surfaces, exactly as
// fcl::collide() reports it for meshes (and so as OMPL.app sees it): a robot
// wholly inside a closed obstacle touches no triangle and is valid.
//
// What makes it faster than calling fcl::collide() per check, for the same
// answer on every state:
//  - one request, one result, one traversal node per model pair, built once;
//    the traversal is run directly, without fcl::collide()'s dispatch;
//  - a robot whose sphere tree clears the world's distance grid
//    (ClearanceField) is free without any triangle test: the grid's
//    distances are exact lower bounds, so this never changes an answer;
//  - robot pairs whose bounding spheres are apart are skipped.
// With margin > 0, contact means "closer than margin" (FCL distance queries
// where the clearance test cannot decide).

#include <cstddef>
#include <memory>

#include "nncd/collision/checker.hpp"
#include "nncd/collision/scene.hpp"

namespace nncd {

class FclChecker final : public Checker {
 public:
  /// Throws InputError when a robot has no triangles.
  explicit FclChecker(const Scene& scene, const CheckerOptions& options = {});
  ~FclChecker() override;
  FclChecker(const FclChecker&) = delete;
  FclChecker& operator=(const FclChecker&) = delete;

  std::string name() const override { return "fcl"; }
  int state_size() const override;
  bool valid(const double* state) override;
  /// With a bounding volume FCL has distance queries for (OBBRSS, RSS, kIOS).
  bool takes_robot_margins() const override;
  void set_robot_margins(const double* margins) override;

  /// Seconds the constructor took: the models, and the clearance field when
  /// it is built at set-up (clearance_field=on).
  double setup_seconds() const;
  /// Seconds spent building the clearance field (0 until it is built).
  double field_seconds() const;
  /// Whether the clearance field is in use: at once under
  /// clearance_field=on, after enough traversals under lazy, never under off.
  bool field_built() const;
  /// Bytes of the start-cut grids (where a traversal against the world
  /// starts, docs/DESIGN.md "The FCL checker"): 0 when the world is too
  /// small for one (or the bounding volume is not OBBRSS or OBB).
  std::size_t start_cut_bytes() const;

  struct Impl;  // one per bounding-volume type, in fcl_checker.cpp

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace nncd
