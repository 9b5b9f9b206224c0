#include "nncd/local/motion_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace nncd {

namespace {

// Rounding in the interpolation and here (acos near 1, the slerp's lerp for
// nearly equal rotations) is far below this relative slack.
constexpr double kSlack = 1.0 + 1e-9;

// The SO(2) interpolation's turn: the shorter way round, as so2.hpp.
double planar_turn(double from, double to) {
  double diff = std::remainder(to - from, 2.0 * std::numbers::pi);
  return std::abs(diff);
}

// The angle of the rotation between two quaternions (x, y, z, w), along the
// shorter arc that slerp takes.
double spatial_turn(const double* qa, const double* qb) {
  double dot = 0.0, na = 0.0, nb = 0.0;
  for (int k = 0; k < 4; ++k) {
    dot += qa[k] * qb[k];
    na += qa[k] * qa[k];
    nb += qb[k] * qb[k];
  }
  const double cosine = std::min(1.0, std::abs(dot) / std::sqrt(na * nb));
  return 2.0 * std::acos(cosine);
}

}  // namespace

MotionSweep MotionSweep::of_scene(const Scene& scene) {
  MotionSweep out;
  out.layout_ = scene.pose == PoseKind::kPlanar ? Layout::kPlanar : Layout::kSpatial;
  for (const Geometry& robot : scene.robots) out.radii_.push_back(robot.mesh.radius_about(Vec3::Zero()));
  return out;
}

MotionSweep MotionSweep::of_point(int dimension) {
  if (dimension < 1) throw std::invalid_argument("MotionSweep::of_point: dimension must be >= 1");
  MotionSweep out;
  out.layout_ = Layout::kPoint;
  out.dimension_ = dimension;
  out.radii_.assign(1, 0.0);
  return out;
}

void MotionSweep::segment_sweep(const double* a, const double* b, int n, double* out) const {
  if (n < 1) throw std::invalid_argument("MotionSweep::segment_sweep: n must be >= 1");
  const double per_segment = kSlack / n;
  if (layout_ == Layout::kPoint) {
    double d2 = 0.0;
    for (int k = 0; k < dimension_; ++k) d2 += (b[k] - a[k]) * (b[k] - a[k]);
    out[0] = std::sqrt(d2) * per_segment;
    return;
  }
  const bool planar = layout_ == Layout::kPlanar;
  const int pose = planar ? 3 : 7, axes = planar ? 2 : 3;
  for (int r = 0; r < robot_count(); ++r) {
    const double* pa = a + r * pose;
    const double* pb = b + r * pose;
    double t2 = 0.0;
    for (int k = 0; k < axes; ++k) t2 += (pb[k] - pa[k]) * (pb[k] - pa[k]);
    const double turn = planar ? planar_turn(pa[2], pb[2]) : spatial_turn(pa + 3, pb + 3);
    out[r] = (std::sqrt(t2) + radii_[r] * turn) * per_segment;
  }
}

}  // namespace nncd
