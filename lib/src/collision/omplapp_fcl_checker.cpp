#include "nncd/collision/omplapp_fcl_checker.hpp"

#include <vector>

#include <fcl/fcl.h>

namespace nncd {

struct OmplAppFclChecker::Impl {
  using Model = fcl::BVHModel<fcl::OBBRSSd>;

  Scene frame;                   // poses and bounds only
  std::unique_ptr<Model> world;  // null for an empty world
  std::vector<std::unique_ptr<Model>> robots;

  // OMPL.app's pose callback: a translation and a quaternion (SE(3)), or
  // (x, y, 0) and a turn about z (SE(2)), made into a transform per call.
  fcl::Transform3d transform(const double* state, int robot) const {
    const double* p = state + robot * frame.pose_size();
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    if (frame.pose == PoseKind::kPlanar) {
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
};

OmplAppFclChecker::OmplAppFclChecker(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.frame.pose = scene.pose;
  m.frame.bounds = scene.bounds;
  m.frame.robot_robot = scene.robot_robot;
  m.frame.robots.resize(scene.robots.size());
  if (!scene.obstacles.mesh.empty()) m.world = Impl::soup(scene.obstacles.mesh);
  for (const Geometry& robot : scene.robots) m.robots.push_back(Impl::soup(robot.mesh));
}

OmplAppFclChecker::~OmplAppFclChecker() = default;

int OmplAppFclChecker::state_size() const { return impl_->frame.state_size(); }

bool OmplAppFclChecker::valid(const double* state) {
  Impl& m = *impl_;
  ++stats_.calls;
  if (!m.frame.within_bounds(state)) {
    ++stats_.out_of_bounds;
    ++stats_.invalid;
    return false;
  }
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  const int robots = m.frame.robot_count();
  if (m.world) {  // OMPL.app: environment_.num_tris > 0
    for (int i = 0; i < robots; ++i) {
      const fcl::Transform3d tf = m.transform(state, i);
      ++stats_.narrow_phase;
      if (fcl::collide(m.robots[i].get(), tf, m.world.get(), fcl::Transform3d::Identity(), request, result) > 0) {
        ++stats_.invalid;
        return false;
      }
    }
  }
  if (m.frame.robot_robot) {
    for (int i = 0; i < robots; ++i) {
      const fcl::Transform3d ti = m.transform(state, i);
      for (int j = i + 1; j < robots; ++j) {
        const fcl::Transform3d tj = m.transform(state, j);
        ++stats_.narrow_phase;
        if (fcl::collide(m.robots[i].get(), ti, m.robots[j].get(), tj, request, result) > 0) {
          ++stats_.invalid;
          return false;
        }
      }
    }
  }
  return true;
}

}  // namespace nncd
