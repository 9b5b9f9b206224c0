#pragma once
// FCL called exactly the way OMPL.app calls it (omplapp/geometry/detail/
// FCLMethodWrapper.h, FCL 0.7 API): the checker of the paper's software
// stack (`nncd plan --stack ompl --checker omplapp_fcl`), and the peer
// nncd's own fcl checker is measured and checked against. The world and
// every robot are OBBRSS BVH models of triangle soups (three fresh vertices
// per triangle), and each validity check
//   - tests the bounds first (OMPL's SpaceInformation::satisfiesBounds),
//   - makes a fresh CollisionRequest and CollisionResult,
//   - builds each robot's transform from its state, and calls
//     fcl::collide(robot, tf, world, identity, request, result) per robot,
//     then per pair of robots (OMPL.app's self-collision loop).
// No margins: OMPL.app inflates nothing (the registry gives it no options).

#include <memory>
#include <string>

#include "nncd/collision/checker.hpp"
#include "nncd/collision/scene.hpp"

namespace nncd {

class OmplAppFclChecker final : public Checker {
 public:
  explicit OmplAppFclChecker(const Scene& scene);
  ~OmplAppFclChecker() override;
  OmplAppFclChecker(const OmplAppFclChecker&) = delete;
  OmplAppFclChecker& operator=(const OmplAppFclChecker&) = delete;

  std::string name() const override { return "omplapp_fcl"; }
  int state_size() const override;
  bool valid(const double* state) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nncd
