#pragma once
// The peer of nncd's FCL checker: FCL called the way OMPL.app calls it
// (omplapp/geometry/detail/FCLMethodWrapper.h, FCL 0.7 API): the world and
// every robot are OBBRSS BVH models of triangle soups (three fresh vertices
// per triangle), and each validity check
//   - tests the bounds first (OMPL's SpaceInformation::satisfiesBounds),
//   - makes a fresh CollisionRequest and CollisionResult,
//   - builds each robot's transform from its state, and calls
//     fcl::collide(robot, tf, world, identity, request, result) per robot,
//     then per pair of robots (OMPL.app's self-collision loop).
// Header-only so that tests can check nncd's answers against it too.

#include <memory>
#include <vector>

#include <fcl/fcl.h>

#include "nncd/collision/checker.hpp"
#include "nncd/collision/scene.hpp"

namespace nncd::peers {

class OmplAppFclChecker final : public Checker {
 public:
  using Model = fcl::BVHModel<fcl::OBBRSSd>;

  explicit OmplAppFclChecker(const Scene& scene) : scene_frame_(scene) {
    for (Geometry& robot : scene_frame_.robots) robot = Geometry{};
    scene_frame_.obstacles = Geometry{};
    if (!scene.obstacles.mesh.empty()) world_ = soup(scene.obstacles.mesh);
    for (const Geometry& robot : scene.robots) robots_.push_back(soup(robot.mesh));
  }

  std::string name() const override { return "omplapp_fcl"; }
  int state_size() const override { return scene_frame_.state_size(); }

  bool valid(const double* state) override {
    ++stats_.calls;
    if (!scene_frame_.within_bounds(state)) {
      ++stats_.out_of_bounds;
      ++stats_.invalid;
      return false;
    }
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    const int robots = scene_frame_.robot_count();
    if (world_) {  // OMPL.app: environment_.num_tris > 0
      for (int i = 0; i < robots; ++i) {
        const fcl::Transform3d tf = transform(state, i);
        ++stats_.narrow_phase;
        if (fcl::collide(robots_[i].get(), tf, world_.get(), fcl::Transform3d::Identity(), request, result) > 0) {
          ++stats_.invalid;
          return false;
        }
      }
    }
    if (scene_frame_.robot_robot) {
      for (int i = 0; i < robots; ++i) {
        const fcl::Transform3d ti = transform(state, i);
        for (int j = i + 1; j < robots; ++j) {
          const fcl::Transform3d tj = transform(state, j);
          ++stats_.narrow_phase;
          if (fcl::collide(robots_[i].get(), ti, robots_[j].get(), tj, request, result) > 0) {
            ++stats_.invalid;
            return false;
          }
        }
      }
    }
    return true;
  }

 private:
  // OMPL.app's pose callback: a translation and a quaternion (SE(3)), or
  // (x, y, 0) and a turn about z (SE(2)), made into a transform per call.
  fcl::Transform3d transform(const double* state, int robot) const {
    const double* p = state + robot * scene_frame_.pose_size();
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    if (scene_frame_.pose == PoseKind::kPlanar) {
      tf.linear() = fcl::AngleAxisd(p[2], fcl::Vector3d::UnitZ()).toRotationMatrix();
      tf.translation() = fcl::Vector3d(p[0], p[1], 0.0);
    } else {
      tf.linear() = fcl::Quaterniond(p[6], p[3], p[4], p[5]).toRotationMatrix();
      tf.translation() = fcl::Vector3d(p[0], p[1], p[2]);
    }
    return tf;
  }

  static std::unique_ptr<Model> soup(const TriangleMesh& mesh) {
    std::vector<fcl::Vector3d> points;
    std::vector<fcl::Triangle> triangles;
    for (const auto& t : mesh.triangles) {
      const int base = static_cast<int>(points.size());
      for (int k = 0; k < 3; ++k) points.push_back(mesh.vertices[t[k]]);
      triangles.emplace_back(base, base + 1, base + 2);
    }
    auto model = std::make_unique<Model>();
    model->beginModel();
    model->addSubModel(points, triangles);
    model->endModel();
    model->computeLocalAABB();
    return model;
  }

  Scene scene_frame_;             // poses and bounds only
  std::unique_ptr<Model> world_;  // null for an empty world
  std::vector<std::unique_ptr<Model>> robots_;
};

}  // namespace nncd::peers
