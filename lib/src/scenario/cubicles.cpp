// 3D cubicles (paper Sec. 4.3-5.3, Fig. 2c): an office floor of six sections
// (3 x 2, each 10 x 8 x 3) behind walls with doorways, each section a slalom
// of cubicle partitions with desks, and l L-shaped robots (SE(3)^l, d = 6l),
// robot i crossing section i from its west bay to its east bay.
//
// The world does not depend on l (the paper varies l on one office), so m
// grows by the robots' 24 triangles each. Within a section (local frame,
// origin at its south-west corner) three partitions, 2 m high, stand at
// x = 2.5, 5 and 7.5, each leaving a 1.6 m gap at alternate ends (north,
// south, north), so the way along the floor is a slalom; a beam under the
// ceiling above each partition leaves a 0.5 m slot over it, a narrow passage
// that a robot lying flat can take instead. A desk (top and pedestal) stands
// in each bay away from the slalom's path. Doorways between sections sit off
// the robots' paths: robots can meet, but rarely need to.
//
// Everything is a box (the box, libccd and FCL checkers all apply). The
// straight line from start to goal runs through the first partition.
//
// furniture=0 keeps the walls and doorways only: six open rooms, closer to
// OMPL.app's cubicles at the scale of its robot, where a tree planner's
// extensions mostly succeed (the study runs RRT* against d on both).
//
// sections=1 is the paper's multi-robot set-up ("robots are placed in
// different sections of the workspace and can reach their target with
// little robot-robot interaction"): robot i's translation is bounded by its
// own section (Problem::robot_bounds), so it samples there and a tree keeps
// growing as l grows; sections=0 bounds every robot by the whole floor.
// scale=s multiplies every length (s units per metre): OMPL.app's cubicles
// is some 830 units across for a robot of radius ~40, so at scale=25 (a
// floor 750 x 400 x 75) translations outweigh rotations in the C-space
// metric as they do there, which is what Sec. 5.3's heuristic needs.

#include <stdexcept>
#include <string>
#include <vector>

#include "box_scene_checks.hpp"
#include "nncd/core/error.hpp"
#include "nncd/core/format.hpp"
#include "nncd/scenario/scenario.hpp"

namespace nncd {
namespace {

constexpr double kWidth = 10.0, kDepth = 8.0, kHeight = 3.0;  // one section
constexpr int kColumns = 3, kRows = 2;
constexpr double kWall = 0.2;  // wall thickness
constexpr double kDoorWidth = 1.2, kDoorHeight = 2.2;
constexpr double kPartition = 0.06;  // partition thickness
constexpr double kPartitionHeight = 2.0, kBeamBottom = 2.5, kBeamWidth = 0.3;
constexpr double kPartitionGap = 1.6;
static_assert(CubiclesParams::kMaxRobots <= kColumns * kRows);

// Boxes are given in metres and placed at the scenario's scale.
struct Placer {
  Geometry& g;
  double scale;
  void operator()(const Vec3& origin, double x0, double y0, double z0, double x1, double y1, double z1) const {
    g.add_box(scale * (origin + Vec3(x0, y0, z0)), scale * (origin + Vec3(x1, y1, z1)));
  }
};

// The walls of the floor: outer walls, floor and ceiling slabs, and the
// walls between sections with one doorway (and its lintel) each.
void add_walls(const Placer& add) {
  const double w = kColumns * kWidth, h = kRows * kDepth, t = kWall;
  const Vec3 o = Vec3::Zero();
  add(o, -t, -t, 0, w + t, 0, kHeight);                // south
  add(o, -t, h, 0, w + t, h + t, kHeight);             // north
  add(o, -t, 0, 0, 0, h, kHeight);                     // west
  add(o, w, 0, 0, w + t, h, kHeight);                  // east
  add(o, -t, -t, -t, w + t, h + t, 0);                 // floor
  add(o, -t, -t, kHeight, w + t, h + t, kHeight + t);  // ceiling
  // North-south walls between columns; the doorway near each row's south end.
  for (int c = 1; c < kColumns; ++c)
    for (int r = 0; r < kRows; ++r) {
      const double x = c * kWidth, y = r * kDepth, d0 = y + 0.6, d1 = d0 + kDoorWidth;
      add(o, x - t / 2, y, 0, x + t / 2, d0, kHeight);
      add(o, x - t / 2, d1, 0, x + t / 2, y + kDepth, kHeight);
      add(o, x - t / 2, d0, kDoorHeight, x + t / 2, d1, kHeight);
    }
  // East-west walls between rows; the doorway in each column's second bay.
  for (int r = 1; r < kRows; ++r)
    for (int c = 0; c < kColumns; ++c) {
      const double y = r * kDepth, x = c * kWidth, d0 = x + 3.6, d1 = d0 + kDoorWidth;
      add(o, x, y - t / 2, 0, d0, y + t / 2, kHeight);
      add(o, d1, y - t / 2, 0, x + kWidth, y + t / 2, kHeight);
      add(o, d0, y - t / 2, kDoorHeight, d1, y + t / 2, kHeight);
    }
}

void add_desk(const Placer& add, const Vec3& o, double x0, double y0, double x1, double y1) {
  add(o, x0, y0, 0.72, x1, y1, 0.76);                    // top
  add(o, x0, y0, 0.0, x0 + 0.45 * (x1 - x0), y1, 0.72);  // pedestal under one end
}

// The partitions, beams and desks of the section whose south-west corner is `o`.
void add_section(const Placer& add, const Vec3& o) {
  const double xs[3] = {2.5, 5.0, 7.5};
  for (int i = 0; i < 3; ++i) {
    const bool gap_north = i != 1;
    const double y0 = gap_north ? 0.0 : kPartitionGap, y1 = gap_north ? kDepth - kPartitionGap : kDepth;
    add(o, xs[i] - kPartition / 2, y0, 0, xs[i] + kPartition / 2, y1, kPartitionHeight);
    add(o, xs[i] - kBeamWidth / 2, 0, kBeamBottom, xs[i] + kBeamWidth / 2, kDepth, kHeight);
  }
  add_desk(add, o, 0.1, 0.5, 0.8, 2.0);    // west bay, south, against the wall
  add_desk(add, o, 2.56, 0.5, 3.26, 2.0);  // second bay, against partition 1's closed side
  add_desk(add, o, 5.06, 5.5, 5.76, 7.0);  // third bay, against partition 2's closed side
  add_desk(add, o, 9.2, 5.5, 9.9, 7.0);    // east bay, north, against the wall
}

// The L: a 1.0 m arm along x and a 0.6 m arm along y at its west end, both
// 0.25 m square in section; the frame origin is on the long arm's axis.
Geometry l_robot(double scale) {
  Geometry g;
  const Placer add{g, scale};
  add(Vec3::Zero(), -0.4, -0.125, -0.125, 0.6, 0.125, 0.125);
  add(Vec3::Zero(), -0.4, 0.125, -0.125, -0.15, 0.725, 0.125);
  return g;
}

std::vector<double> coordinates(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

Problem make_cubicles(const CubiclesParams& params) {
  if (params.robots < 1 || params.robots > CubiclesParams::kMaxRobots)
    throw InputError("cubicles: robots=" + std::to_string(params.robots) + " is out of range; accepted: 1.." +
                     std::to_string(CubiclesParams::kMaxRobots));
  if (!(params.scale >= CubiclesParams::kMinScale && params.scale <= CubiclesParams::kMaxScale))
    throw InputError(std::string("cubicles: scale=")
                         .append(format_number(params.scale))
                         .append(" is out of range; accepted: [")
                         .append(format_number(CubiclesParams::kMinScale))
                         .append(", ")
                         .append(format_number(CubiclesParams::kMaxScale))
                         .append("]"));
  const double s = params.scale;
  Scene scene;
  scene.pose = PoseKind::kSpatial;
  scene.bounds = Eigen::AlignedBox3d(Vec3::Zero(), s * Vec3(kColumns * kWidth, kRows * kDepth, kHeight));
  const Placer add{scene.obstacles, s};
  add_walls(add);
  if (params.furniture)
    for (int r = 0; r < kRows; ++r)
      for (int c = 0; c < kColumns; ++c) add_section(add, Vec3(c * kWidth, r * kDepth, 0.0));

  Problem problem;
  // The defaults keep the historical name, without their keys.
  problem.name = std::string("cubicles:") + (params.furniture ? "" : "furniture=0,") +
                 "robots=" + std::to_string(params.robots) + (s == 1.0 ? "" : ",scale=" + format_number(s)) +
                 (params.sections ? ",sections=1" : "");
  for (int i = 0; i < params.robots; ++i) {
    scene.robots.push_back(l_robot(s));
    // Sections row by row; start in the west bay upright, goal in the east
    // bay turned half a turn about z (quaternion (0, 0, 1, 0)).
    const Vec3 o((i % kColumns) * kWidth, (i / kColumns) * kDepth, 0.0);
    const Vec3 start = s * (o + Vec3(1.2, 4.0, 1.0)), goal = s * (o + Vec3(8.8, 4.0, 1.0));
    problem.start.insert(problem.start.end(), {start.x(), start.y(), start.z(), 0.0, 0.0, 0.0, 1.0});
    problem.goal.insert(problem.goal.end(), {goal.x(), goal.y(), goal.z(), 0.0, 0.0, 1.0, 0.0});
    if (params.sections)
      problem.robot_bounds.push_back({coordinates(s * o), coordinates(s * (o + Vec3(kWidth, kDepth, kHeight)))});
  }
  problem.lower = coordinates(scene.bounds.min());
  problem.upper = coordinates(scene.bounds.max());
  detail::require_clear(scene, problem.start, "cubicles: start", 0.1 * s);
  detail::require_clear(scene, problem.goal, "cubicles: goal", 0.1 * s);
  problem.scene = std::move(scene);
  return problem;
}

}  // namespace nncd
