#include "nncd/collision/ccd_checker.hpp"

#include <ccd/ccd.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "aabb_tree.hpp"
#include "check_order.hpp"
#include "nncd/core/error.hpp"

namespace nncd {

namespace {

using detail::Aabb;

// What libccd sees of one convex part: its points (already in the world),
// an interior point (MPR's portal origin) and the inflation radius.
struct Hull {
  const Vec3* points = nullptr;
  std::uint32_t count = 0;
  Vec3 centre = Vec3::Zero();
  double margin = 0.0;
};

// Support of the hull (+ ball of radius margin) along dir; dir need not be
// unit (GJK passes raw search directions).
void support(const void* object, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const Hull& hull = *static_cast<const Hull*>(object);
  const double dx = dir->v[0], dy = dir->v[1], dz = dir->v[2];
  const Vec3* best = hull.points;
  double best_dot = best->x() * dx + best->y() * dy + best->z() * dz;
  for (std::uint32_t i = 1; i < hull.count; ++i) {
    const Vec3& p = hull.points[i];
    const double d = p.x() * dx + p.y() * dy + p.z() * dz;
    if (d > best_dot) best_dot = d, best = &p;
  }
  out->v[0] = best->x();
  out->v[1] = best->y();
  out->v[2] = best->z();
  if (hull.margin > 0.0) {
    const double norm = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (norm > 0.0) {
      const double s = hull.margin / norm;
      out->v[0] += s * dx;
      out->v[1] += s * dy;
      out->v[2] += s * dz;
    }
  }
}

void centre(const void* object, ccd_vec3_t* out) {
  const Hull& hull = *static_cast<const Hull*>(object);
  out->v[0] = hull.centre.x();
  out->v[1] = hull.centre.y();
  out->v[2] = hull.centre.z();
}

// GJK's first direction: from the first centre towards the second, where
// the origin of the Minkowski difference lies as seen from its centre.
void first_dir(const void* a, const void* b, ccd_vec3_t* dir) {
  const Vec3 d = static_cast<const Hull*>(b)->centre - static_cast<const Hull*>(a)->centre;
  if (d.squaredNorm() > 0.0) {
    dir->v[0] = d.x(), dir->v[1] = d.y(), dir->v[2] = d.z();
  } else {
    dir->v[0] = 1.0, dir->v[1] = 0.0, dir->v[2] = 0.0;
  }
}

Aabb aabb_of(const Vec3* points, std::uint32_t count, double grow) {
  Aabb box;
  for (int a = 0; a < 3; ++a) box.lo[a] = box.hi[a] = points[0][a];
  for (std::uint32_t i = 1; i < count; ++i)
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = std::min(box.lo[a], points[i][a]);
      box.hi[a] = std::max(box.hi[a], points[i][a]);
    }
  box.inflate(grow);
  return box;
}

Vec3 mean_of(const std::vector<Vec3>& points) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

// Validates one body's parts.
void check_parts(const Geometry& body, const std::string& who, bool need_one) {
  if (!body.convex_exact)
    throw InputError("ccd checker: " + who +
                     " lacks exact convex parts (it holds an arbitrary mesh); use the fcl checker");
  if (need_one && body.convex_parts.empty()) throw InputError("ccd checker: " + who + " has no convex parts");
  for (std::size_t k = 0; k < body.convex_parts.size(); ++k) {
    const auto& points = body.convex_parts[k].points;
    if (points.empty())
      throw InputError("ccd checker: " + who + ", convex part " + std::to_string(k) + " has no point");
    for (const Vec3& p : points)
      if (!p.allFinite())
        throw InputError("ccd checker: " + who + ", convex part " + std::to_string(k) + " has a non-finite point");
  }
}

// Below this progress MPR stops refining (libccd's default, 1e-4, would let
// penetrations that shallow pass as free). On polytopes refinement ends
// exactly anyway, once the new support point repeats a portal vertex.
constexpr double kMprTolerance = 1e-12;
// GJK on polytopes ends in a few dozen steps; the cap only guards a cycle.
constexpr unsigned long kMaxIterations = 1000;

}  // namespace

struct CcdChecker::Impl {
  // A robot's parts in its own frame, points of all parts in one array.
  struct Robot {
    std::vector<Vec3> points;
    std::vector<std::uint32_t> offsets;  // part k: points[offsets[k], offsets[k + 1])
    std::vector<Vec3> centres;
  };
  // A robot placed by the current state (scratch, sized once).
  struct Placed {
    std::vector<Vec3> points;  // world points, same layout as Robot::points
    std::vector<Hull> hulls;   // views into `points`
    std::vector<Aabb> boxes;   // world AABB of each part, grown by the margin
    Aabb bounds;
    double margin = 0.0;  // this robot's (set_robot_margins), in every hull too
  };

  Scene frame;  // pose kind, bounds, robot count (no geometry)
  CcdAlgorithm algorithm = CcdAlgorithm::kGjk;
  double margin = 0.0;
  ccd_t ccd{};
  std::vector<Robot> robots;
  std::vector<Placed> placed;
  std::vector<Vec3> world_points;
  std::vector<Hull> world_hulls;
  detail::AabbTree world_tree;

  bool intersect(const Hull& a, const Hull& b) const {
    return (algorithm == CcdAlgorithm::kGjk ? ccdGJKIntersect(&a, &b, &ccd) : ccdMPRIntersect(&a, &b, &ccd)) != 0;
  }

  void place(const double* state, int r) {
    const Eigen::Isometry3d pose = frame.robot_pose(state, r);
    const Robot& robot = robots[r];
    Placed& p = placed[r];
    for (std::size_t i = 0; i < robot.points.size(); ++i) p.points[i] = pose * robot.points[i];
    for (std::size_t k = 0; k < p.hulls.size(); ++k) {
      Hull& hull = p.hulls[k];
      hull.centre = pose * robot.centres[k];
      p.boxes[k] = aabb_of(hull.points, hull.count, p.margin);
      if (k == 0)
        p.bounds = p.boxes[k];
      else
        p.bounds.extend(p.boxes[k]);
    }
  }

  bool hits_world(int r, CheckStats& stats) const {
    const Placed& p = placed[r];
    const std::uint64_t before = stats.narrow_phase;
    for (std::size_t k = 0; k < p.hulls.size(); ++k) {
      const Hull& hull = p.hulls[k];
      const bool hit = world_tree.any_of_overlapping(p.boxes[k], [&](std::uint32_t id) {
        ++stats.narrow_phase;
        return intersect(hull, world_hulls[id]);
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
    for (std::size_t i = 0; i < pa.hulls.size(); ++i)
      for (std::size_t j = 0; j < pb.hulls.size(); ++j) {
        if (!pa.boxes[i].overlaps(pb.boxes[j])) continue;
        ++stats.narrow_phase;
        if (intersect(pa.hulls[i], pb.hulls[j])) return true;
      }
    return false;
  }
};

CcdChecker::CcdChecker(const Scene& scene, CcdAlgorithm algorithm, const CheckerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (!std::isfinite(options.margin) || options.margin < 0.0)
    throw InputError("ccd checker: margin must be finite and >= 0, got " + std::to_string(options.margin));
  Impl& m = *impl_;
  m.algorithm = algorithm;
  m.margin = options.margin;
  m.frame.pose = scene.pose;
  m.frame.bounds = scene.bounds;
  m.frame.robot_robot = scene.robot_robot;
  m.frame.robots.resize(scene.robots.size());

  CCD_INIT(&m.ccd);
  m.ccd.first_dir = first_dir;
  m.ccd.support1 = m.ccd.support2 = support;
  m.ccd.center1 = m.ccd.center2 = centre;
  m.ccd.max_iterations = kMaxIterations;
  m.ccd.mpr_tolerance = kMprTolerance;

  m.robots.resize(scene.robots.size());
  m.placed.resize(scene.robots.size());
  for (std::size_t r = 0; r < scene.robots.size(); ++r) {
    check_parts(scene.robots[r], "robot " + std::to_string(r), true);
    Impl::Robot& robot = m.robots[r];
    robot.offsets.push_back(0);
    for (const ConvexPart& part : scene.robots[r].convex_parts) {
      robot.points.insert(robot.points.end(), part.points.begin(), part.points.end());
      robot.offsets.push_back(static_cast<std::uint32_t>(robot.points.size()));
      robot.centres.push_back(mean_of(part.points));
    }
    // Scratch: sized here, never again, so the hulls' pointers stay valid.
    Impl::Placed& p = m.placed[r];
    p.margin = options.margin;
    p.points.resize(robot.points.size());
    p.boxes.resize(robot.centres.size());
    for (std::size_t k = 0; k < robot.centres.size(); ++k) {
      Hull hull;
      hull.points = p.points.data() + robot.offsets[k];
      hull.count = robot.offsets[k + 1] - robot.offsets[k];
      hull.margin = options.margin;
      p.hulls.push_back(hull);
    }
  }

  check_parts(scene.obstacles, "the world (obstacles)", false);
  std::vector<std::uint32_t> offsets{0};
  for (const ConvexPart& part : scene.obstacles.convex_parts) {
    m.world_points.insert(m.world_points.end(), part.points.begin(), part.points.end());
    offsets.push_back(static_cast<std::uint32_t>(m.world_points.size()));
  }
  std::vector<Aabb> boxes;
  for (std::size_t k = 0; k < scene.obstacles.convex_parts.size(); ++k) {
    Hull hull;
    hull.points = m.world_points.data() + offsets[k];
    hull.count = offsets[k + 1] - offsets[k];
    hull.centre = mean_of(scene.obstacles.convex_parts[k].points);
    m.world_hulls.push_back(hull);
    boxes.push_back(aabb_of(hull.points, hull.count, 0.0));
  }
  m.world_tree.build(boxes);
}

CcdChecker::~CcdChecker() = default;

std::string CcdChecker::name() const { return impl_->algorithm == CcdAlgorithm::kGjk ? "ccd_gjk" : "ccd_mpr"; }

int CcdChecker::state_size() const { return impl_->frame.state_size(); }

CcdAlgorithm CcdChecker::algorithm() const { return impl_->algorithm; }

void CcdChecker::set_robot_margins(const double* margins) {
  for (std::size_t r = 0; r < impl_->placed.size(); ++r) {
    Impl::Placed& p = impl_->placed[r];
    p.margin = margins ? margins[r] : impl_->margin;
    for (Hull& hull : p.hulls) hull.margin = p.margin;
  }
}

bool CcdChecker::valid(const double* state) {
  Impl& m = *impl_;
  return detail::check_in_order(
      m.frame, state, stats_, [&](int r) { m.place(state, r); }, [&](int r) { return m.hits_world(r, stats_); },
      [&](int a, int b) { return m.robots_hit(a, b, stats_); });
}

}  // namespace nncd
