// 2D random polygons (paper Sec. 4.3, Fig. 2b and 7): random convex polygons,
// extruded to prisms over a fixed z slab, added one at a time to a square
// map, and k planar robots that swap antipodal places on a ring.
//
// The polygon sequence depends on the seed alone (not on the polygon or robot
// count), so polygons = j is a prefix of polygons = j + 1 and m grows one
// polygon at a time, as in the paper's experiment. Each new polygon is drawn
// again until it keeps
//  - kGap from every earlier polygon and kGap / 2 from the map's border,
//    so the robot, whose circumscribed radius is below kGap / 2, passes
//    between any two polygons in any orientation: the free space of one
//    robot is connected, whatever the count;
//  - kSlotClearance from each of the kSlots ring places, robots or not, so
//    every start and goal is free for every polygon and robot count.
// Robot i starts on ring place kSlotOrder[i] (bit-reversed order, so any k
// robots spread around the ring) and goes to the antipodal place: for even k
// the robots swap in pairs, all through the centre at once; for odd k the last
// one goes to its empty antipodal place.
//
// Robots are pentagons ("arrows", so the heading matters) over a z slab
// strictly inside the polygons' slab, so that under FCL's surface contact a
// robot crossing a polygon's side crosses its side walls.

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "nncd/core/error.hpp"
#include "nncd/core/rng.hpp"
#include "nncd/scenario/scenario.hpp"

namespace nncd {
namespace {

using Vec2 = Eigen::Vector2d;
using Polygon = std::vector<Vec2>;  // convex, counter-clockwise

constexpr double kSide = 100.0;  // the map is [0, kSide]^2
constexpr double kObstacleZ0 = -1.0, kObstacleZ1 = 1.0;
constexpr double kRobotZ0 = -0.5, kRobotZ1 = 0.5;
constexpr double kGap = 3.0;            // > 2 x robot radius (1.4)
constexpr double kSlotClearance = 3.0;  // robot radius + 1.6 of margin
constexpr double kRingRadius = 38.0;
constexpr double kMinRadius = 3.0, kMaxRadius = 9.0;  // polygon circumradius
constexpr int kMinVertices = 4, kMaxVertices = 12;
constexpr int kSlots = 16;
constexpr std::array<int, kSlots> kSlotOrder = {0, 8, 4, 12, 2, 10, 6, 14, 1, 9, 5, 13, 3, 11, 7, 15};
constexpr int kAttempts = 4000;
constexpr double kMinShrink = 0.25;
static_assert(RandomPolygonsParams::kMaxRobots <= kSlots);

Polygon robot_shape() { return {{-1.2, -0.7}, {0.8, -0.7}, {1.4, 0.0}, {0.8, 0.7}, {-1.2, 0.7}}; }

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Andrew's monotone chain; drops collinear points.
Polygon convex_hull(Polygon pts) {
  std::sort(pts.begin(), pts.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  Polygon hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  return hull;
}

double area(const Polygon& p) {
  double a2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a2 += cross(Vec2::Zero(), p[i], p[(i + 1) % p.size()]);
  return 0.5 * a2;
}

double point_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

bool inside(const Vec2& p, const Polygon& poly) {
  for (std::size_t i = 0; i < poly.size(); ++i)
    if (cross(poly[i], poly[(i + 1) % poly.size()], p) < 0.0) return false;
  return true;
}

double point_polygon(const Vec2& p, const Polygon& poly) {
  if (inside(p, poly)) return 0.0;
  double d = INFINITY;
  for (std::size_t i = 0; i < poly.size(); ++i) d = std::min(d, point_segment(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

// Whether an edge normal of `a` separates the two.
bool separated_by(const Polygon& a, const Polygon& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vec2 e = a[(i + 1) % a.size()] - a[i];
    const Vec2 normal(e.y(), -e.x());  // outward for counter-clockwise
    const double edge = normal.dot(a[i]);
    bool all_out = true;
    for (const Vec2& q : b) all_out = all_out && normal.dot(q) > edge;
    if (all_out) return true;
  }
  return false;
}

// Distance between convex polygons: 0 if they meet, else the smallest
// vertex-edge distance (which is where disjoint convex polygons are closest).
double polygon_distance(const Polygon& a, const Polygon& b) {
  if (!separated_by(a, b) && !separated_by(b, a)) return 0.0;
  double d = INFINITY;
  for (const Vec2& p : a)
    for (std::size_t i = 0; i < b.size(); ++i) d = std::min(d, point_segment(p, b[i], b[(i + 1) % b.size()]));
  for (const Vec2& p : b)
    for (std::size_t i = 0; i < a.size(); ++i) d = std::min(d, point_segment(p, a[i], a[(i + 1) % a.size()]));
  return d;
}

Vec2 slot_position(int slot) {
  const double angle = 2.0 * std::numbers::pi * slot / kSlots;
  return Vec2(0.5 * kSide + kRingRadius * std::cos(angle), 0.5 * kSide + kRingRadius * std::sin(angle));
}

// A polygon with its bounding circle, which settles most distance tests.
struct Placed {
  Polygon polygon;
  Vec2 centre;
  double radius;
};

Placed with_circle(Polygon poly) {
  Vec2 c = Vec2::Zero();
  for (const Vec2& v : poly) c += v;
  c /= static_cast<double>(poly.size());
  double r = 0.0;
  for (const Vec2& v : poly) r = std::max(r, (v - c).norm());
  return {std::move(poly), c, r};
}

// Polygon `index` of the sequence, given the earlier ones. Every draw comes
// from `rng`, which only this sequence uses, so the result depends on the
// seed and the index alone.
Placed next_polygon(Rng& rng, const std::vector<Placed>& earlier, int index, std::uint64_t seed) {
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    const Vec2 centre(rng.uniform(0.0, kSide), rng.uniform(0.0, kSide));
    // Late in a crowded map, smaller polygons fill the holes left: after half
    // the attempts the radius shrinks, down to kMinShrink of its draw.
    const double late = std::max(0.0, 2.0 * attempt / kAttempts - 1.0);
    const double radius = rng.uniform(kMinRadius, kMaxRadius) * (1.0 - (1.0 - kMinShrink) * late);
    const int n = kMinVertices + static_cast<int>(rng.below(kMaxVertices - kMinVertices + 1));
    const double phase = rng.uniform(0.0, 2.0 * std::numbers::pi);
    Polygon pts;
    for (int j = 0; j < n; ++j) {
      // One vertex per sector, so the vertices go round the centre.
      const double angle = phase + 2.0 * std::numbers::pi * (j + 0.8 * rng.uniform01()) / n;
      const double r = radius * rng.uniform(0.6, 1.0);
      pts.push_back(centre + r * Vec2(std::cos(angle), std::sin(angle)));
    }
    Placed next = with_circle(convex_hull(pts));
    const Polygon& poly = next.polygon;
    if (poly.size() < 3 || area(poly) < 0.2 * radius * radius) continue;  // a sliver
    bool ok = true;
    for (const Vec2& v : poly)
      ok = ok && v.x() >= 0.5 * kGap && v.x() <= kSide - 0.5 * kGap && v.y() >= 0.5 * kGap &&
           v.y() <= kSide - 0.5 * kGap;
    for (int s = 0; s < kSlots && ok; ++s) ok = point_polygon(slot_position(s), poly) >= kSlotClearance;
    for (std::size_t e = 0; e < earlier.size() && ok; ++e) {
      const Placed& other = earlier[e];
      const bool far = (next.centre - other.centre).norm() - next.radius - other.radius >= kGap;
      ok = far || polygon_distance(poly, other.polygon) >= kGap;
    }
    if (ok) return next;
  }
  throw InputError("random_polygons: polygon " + std::to_string(index + 1) + " does not fit in the map for seed=" +
                   std::to_string(seed) + "; accepted: polygons <= " + std::to_string(index) + " for this seed");
}

Polygon placed(const Polygon& shape, double x, double y, double theta) {
  const Eigen::Rotation2Dd rot(theta);
  Polygon out;
  for (const Vec2& v : shape) out.push_back(rot * v + Vec2(x, y));
  return out;
}

void require_clear(const std::vector<Polygon>& obstacles, const std::vector<double>& state, int robots,
                   const char* which) {
  std::vector<Polygon> bodies;
  for (int r = 0; r < robots; ++r)
    bodies.push_back(placed(robot_shape(), state[3 * r], state[3 * r + 1], state[3 * r + 2]));
  for (int r = 0; r < robots; ++r) {
    for (const Polygon& o : obstacles)
      if (polygon_distance(bodies[r], o) < 0.5)
        throw std::logic_error(std::string("random_polygons: ") + which + " of robot " + std::to_string(r) +
                               " collides");
    for (int q = r + 1; q < robots; ++q)
      if (polygon_distance(bodies[r], bodies[q]) < 0.5)
        throw std::logic_error(std::string("random_polygons: ") + which + " robots collide");
  }
}

}  // namespace

Problem make_random_polygons(const RandomPolygonsParams& params) {
  if (params.polygons < 0 || params.polygons > RandomPolygonsParams::kMaxPolygons)
    throw InputError("random_polygons: polygons=" + std::to_string(params.polygons) +
                     " is out of range; accepted: 0.." + std::to_string(RandomPolygonsParams::kMaxPolygons));
  if (params.robots < 1 || params.robots > RandomPolygonsParams::kMaxRobots)
    throw InputError("random_polygons: robots=" + std::to_string(params.robots) + " is out of range; accepted: 1.." +
                     std::to_string(RandomPolygonsParams::kMaxRobots));

  Rng rng(params.seed);
  std::vector<Placed> sequence;
  for (int i = 0; i < params.polygons; ++i) sequence.push_back(next_polygon(rng, sequence, i, params.seed));
  std::vector<Polygon> polygons;
  for (Placed& p : sequence) polygons.push_back(std::move(p.polygon));

  Scene scene;
  scene.pose = PoseKind::kPlanar;
  scene.bounds = Eigen::AlignedBox3d(Vec3(0.0, 0.0, kObstacleZ0), Vec3(kSide, kSide, kObstacleZ1));
  for (const Polygon& p : polygons) scene.obstacles.add_convex_prism(p, kObstacleZ0, kObstacleZ1);
  for (int r = 0; r < params.robots; ++r) {
    Geometry robot;
    robot.add_convex_prism(robot_shape(), kRobotZ0, kRobotZ1);
    scene.robots.push_back(std::move(robot));
  }

  Problem problem;
  problem.name = "random_polygons:polygons=" + std::to_string(params.polygons) +
                 ",robots=" + std::to_string(params.robots) + ",seed=" + std::to_string(params.seed);
  problem.lower = {0.0, 0.0};
  problem.upper = {kSide, kSide};
  for (int r = 0; r < params.robots; ++r) {
    const Vec2 from = slot_position(kSlotOrder[r]);
    const Vec2 to = slot_position((kSlotOrder[r] + kSlots / 2) % kSlots);
    const double heading = std::atan2(to.y() - from.y(), to.x() - from.x());  // in [-pi, pi]
    const double theta = heading >= std::numbers::pi ? heading - 2.0 * std::numbers::pi : heading;
    problem.start.insert(problem.start.end(), {from.x(), from.y(), theta});
    problem.goal.insert(problem.goal.end(), {to.x(), to.y(), theta});
  }
  require_clear(polygons, problem.start, params.robots, "start");
  require_clear(polygons, problem.goal, params.robots, "goal");
  problem.scene = std::move(scene);
  return problem;
}

}  // namespace nncd
