#include "nncd/collision/box_checker.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "aabb_tree.hpp"
#include "check_order.hpp"
#include "nncd/core/error.hpp"

namespace nncd {

namespace {

using Mat3 = Eigen::Matrix3d;
using detail::Aabb;

// The axes of an oriented box in the frame of the test, with what the edge
// axes need: |u_j x u_k| for the three pairs.
struct Axes {
  Mat3 u;      // columns u_0, u_1, u_2
  Mat3 abs_u;  // |u|, entrywise
  Vec3 x01, x02, x12;

  explicit Axes(const Mat3& m) : u(m), abs_u(m.cwiseAbs()) {
    x01 = u.col(0).cross(u.col(1)).cwiseAbs();
    x02 = u.col(0).cross(u.col(2)).cwiseAbs();
    x12 = u.col(1).cross(u.col(2)).cwiseAbs();
  }
};

// Whether the closed axis-aligned box A (centre 0, half extents a) and the
// closed oriented box B (centre t, axes f.u, half extents b) share a point:
// no separating axis among the 15 candidates.
//
// Edge axes L = e_i x u_j are used unnormalised. Their projections are
// u_k . L = e_i . (u_j x u_k), read off the cross products of the actual
// axes, which is the same polynomial as the dot product: consistent with L
// however small, and exactly 0 for an exactly parallel pair, where
// "|t.L| > ra + rb" reads 0 > 0 and claims nothing.
bool overlaps(const Vec3& t, const Vec3& a, const Axes& f, const Vec3& b) {
  // A's faces.
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > a[i] + f.abs_u.row(i).dot(b)) return false;
  // B's faces (|u_k| = 1, u_k . u_m = 0: B's radius along u_k is b_k).
  for (int k = 0; k < 3; ++k)
    if (std::abs(t.dot(f.u.col(k))) > a.dot(f.abs_u.col(k)) + b[k]) return false;
  // Edge pairs. Rows of |u_j x u_k| give B's radius along e_i x u_j.
  const Vec3* cross_of[3][2] = {{&f.x01, &f.x02}, {&f.x01, &f.x12}, {&f.x02, &f.x12}};
  const int other[3][2] = {{1, 2}, {0, 2}, {0, 1}};
  for (int j = 0; j < 3; ++j) {
    const Vec3 u = f.u.col(j);
    const Vec3 au = f.abs_u.col(j);
    const Vec3& p = *cross_of[j][0];
    const Vec3& q = *cross_of[j][1];
    const double b0 = b[other[j][0]], b1 = b[other[j][1]];
    // i = 0: L = (0, -u_z, u_y)
    if (std::abs(t.z() * u.y() - t.y() * u.z()) > a.y() * au.z() + a.z() * au.y() + b0 * p.x() + b1 * q.x())
      return false;
    // i = 1: L = (u_z, 0, -u_x)
    if (std::abs(t.x() * u.z() - t.z() * u.x()) > a.x() * au.z() + a.z() * au.x() + b0 * p.y() + b1 * q.y())
      return false;
    // i = 2: L = (-u_y, u_x, 0)
    if (std::abs(t.y() * u.x() - t.x() * u.y()) > a.x() * au.y() + a.y() * au.x() + b0 * p.z() + b1 * q.z())
      return false;
  }
  return true;
}

Aabb aabb_of(const Vec3& centre, const Vec3& half) {
  Aabb box;
  for (int i = 0; i < 3; ++i) box.lo[i] = centre[i] - half[i], box.hi[i] = centre[i] + half[i];
  return box;
}

// Validates and converts one body's boxes.
void read_boxes(const Geometry& body, const std::string& who, double grow, std::vector<Vec3>& centres,
                std::vector<Vec3>& halves) {
  if (!body.boxes_exact)
    throw InputError("box checker: " + who +
                     " is not exactly a union of axis-aligned boxes (it holds a mesh or a non-box prism); "
                     "use the fcl or ccd checker");
  for (std::size_t k = 0; k < body.boxes.size(); ++k) {
    const Box& box = body.boxes[k];
    if (!(box.lower.array() <= box.upper.array()).all() || !box.lower.allFinite() || !box.upper.allFinite())
      throw InputError("box checker: " + who + ", box " + std::to_string(k) + " needs finite lower <= upper");
    centres.push_back(0.5 * (box.lower + box.upper));
    halves.push_back((0.5 * (box.upper - box.lower)).array() + grow);
  }
}

}  // namespace

struct BoxChecker::Impl {
  // One robot's boxes, in its own frame; halves include the margin.
  struct Robot {
    std::vector<Vec3> centres, halves;
  };
  // One robot placed by the current state (scratch, sized once).
  struct Placed {
    Mat3 rotation = Mat3::Identity();
    Axes axes{Mat3::Identity()};
    std::vector<Vec3> centres;  // world centre of each box
    std::vector<Aabb> boxes;    // world AABB of each box
    Aabb bounds;                // union of `boxes`
  };

  Scene frame;  // pose kind, bounds, robot count (no geometry)
  std::vector<Robot> robots;
  std::vector<Vec3> world_centres, world_halves;
  detail::AabbTree world_tree;
  std::vector<Placed> placed;

  void place(const double* state, int r) {
    const Eigen::Isometry3d pose = frame.robot_pose(state, r);
    Placed& p = placed[r];
    p.rotation = pose.linear();
    p.axes = Axes(p.rotation);
    const Robot& robot = robots[r];
    for (std::size_t k = 0; k < robot.centres.size(); ++k) {
      p.centres[k] = pose * robot.centres[k];
      p.boxes[k] = aabb_of(p.centres[k], p.axes.abs_u * robot.halves[k]);
      if (k == 0)
        p.bounds = p.boxes[k];
      else
        p.bounds.extend(p.boxes[k]);
    }
  }

  bool hits_world(int r, CheckStats& stats) const {
    const Placed& p = placed[r];
    const Robot& robot = robots[r];
    const std::uint64_t before = stats.narrow_phase;
    for (std::size_t k = 0; k < robot.centres.size(); ++k) {
      const Vec3& centre = p.centres[k];
      const Vec3& half = robot.halves[k];
      const bool hit = world_tree.any_of_overlapping(p.boxes[k], [&](std::uint32_t id) {
        ++stats.narrow_phase;
        return overlaps(centre - world_centres[id], world_halves[id], p.axes, half);
      });
      if (hit) return true;
    }
    if (stats.narrow_phase == before) ++stats.certified_free;
    return false;
  }

  bool robots_hit(int a, int b, CheckStats& stats) const {
    const Placed& pa = placed[a];
    const Placed& pb = placed[b];
    if (!pa.bounds.overlaps(pb.bounds)) return false;
    // Work in a's frame, where a's boxes are axis-aligned.
    const Mat3 to_a = pa.rotation.transpose();
    const Axes axes(to_a * pb.rotation);
    for (std::size_t i = 0; i < pa.centres.size(); ++i) {
      for (std::size_t j = 0; j < pb.centres.size(); ++j) {
        if (!pa.boxes[i].overlaps(pb.boxes[j])) continue;
        ++stats.narrow_phase;
        if (overlaps(to_a * (pb.centres[j] - pa.centres[i]), robots[a].halves[i], axes, robots[b].halves[j]))
          return true;
      }
    }
    return false;
  }
};

BoxChecker::BoxChecker(const Scene& scene, const CheckerOptions& options) : impl_(std::make_unique<Impl>()) {
  if (!std::isfinite(options.margin) || options.margin < 0.0)
    throw InputError("box checker: margin must be finite and >= 0, got " + std::to_string(options.margin));
  Impl& m = *impl_;
  m.frame.pose = scene.pose;
  m.frame.bounds = scene.bounds;
  m.frame.robot_robot = scene.robot_robot;
  m.frame.robots.resize(scene.robots.size());

  m.robots.resize(scene.robots.size());
  m.placed.resize(scene.robots.size());
  for (std::size_t r = 0; r < scene.robots.size(); ++r) {
    const std::string who = "robot " + std::to_string(r);
    read_boxes(scene.robots[r], who, options.margin, m.robots[r].centres, m.robots[r].halves);
    if (m.robots[r].centres.empty()) throw InputError("box checker: " + who + " has no box");
    m.placed[r].centres.resize(m.robots[r].centres.size());
    m.placed[r].boxes.resize(m.robots[r].centres.size());
  }
  read_boxes(scene.obstacles, "the world (obstacles)", 0.0, m.world_centres, m.world_halves);
  std::vector<Aabb> boxes;
  for (std::size_t k = 0; k < m.world_centres.size(); ++k)
    boxes.push_back(aabb_of(m.world_centres[k], m.world_halves[k]));
  m.world_tree.build(boxes);
}

BoxChecker::~BoxChecker() = default;

int BoxChecker::state_size() const { return impl_->frame.state_size(); }

bool BoxChecker::valid(const double* state) {
  Impl& m = *impl_;
  return detail::check_in_order(
      m.frame, state, stats_, [&](int r) { m.place(state, r); }, [&](int r) { return m.hits_world(r, stats_); },
      [&](int a, int b) { return m.robots_hit(a, b, stats_); });
}

}  // namespace nncd
