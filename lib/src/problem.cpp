// Problem: m, the checker of each kind, OBJ export, checker-kind names.

#include "nncd/scenario/problem.hpp"

#include <algorithm>
#include <cctype>

#include "nncd/collision/box_checker.hpp"
#include "nncd/collision/ccd_checker.hpp"
#include "nncd/collision/fcl_checker.hpp"
#include "nncd/collision/hypercube_checker.hpp"
#include "nncd/core/error.hpp"
#include "nncd/core/format.hpp"
#include "nncd/io/mesh_io.hpp"

namespace nncd {
namespace {

// The hypercube's obstacle has zero measure (mu = 0) when lower == upper.
bool has_obstacle(const HypercubeWorld& world) { return world.upper > world.lower; }

const Scene& scene_of(const Problem& problem) {
  if (!problem.scene) throw InputError("problem '" + problem.name + "' has no geometry");
  return *problem.scene;
}

// Which body of `scene` is not exactly what `exact` asks for, or "".
template <class Exact>
std::string first_inexact(const Scene& scene, Exact exact) {
  if (!exact(scene.obstacles)) return "the world";
  for (int r = 0; r < scene.robot_count(); ++r)
    if (!exact(scene.robots[r])) return "robot " + std::to_string(r);
  return "";
}

}  // namespace

std::size_t Problem::triangle_count() const {
  if (hypercube) return has_obstacle(*hypercube) ? 2 * static_cast<std::size_t>(hypercube->dimension) : 0;
  return scene ? scene->triangle_count() : 0;
}

int Problem::state_size() const {
  if (hypercube) return hypercube->dimension;
  return scene ? scene->state_size() : 0;
}

std::unique_ptr<Checker> Problem::make_checker(CheckerKind kind, const CheckerOptions& options) const {
  if (hypercube) return std::make_unique<HypercubeChecker>(*hypercube, options);
  const Scene& s = scene_of(*this);
  switch (kind) {
    case CheckerKind::kFcl:
      return std::make_unique<FclChecker>(s, options);
    case CheckerKind::kCcdGjk:
    case CheckerKind::kCcdMpr: {
      const std::string body = first_inexact(s, [](const Geometry& g) { return g.convex_exact; });
      if (!body.empty())
        throw InputError("problem '" + name + "': checker " + checker_kind_name(kind) + " needs convex parts, but " +
                         body + " is a mesh; use fcl");
      return std::make_unique<CcdChecker>(s, kind == CheckerKind::kCcdGjk ? CcdAlgorithm::kGjk : CcdAlgorithm::kMpr,
                                          options);
    }
    case CheckerKind::kBox: {
      const std::string body = first_inexact(s, [](const Geometry& g) { return g.boxes_exact; });
      if (!body.empty())
        throw InputError("problem '" + name + "': checker box needs boxes, but " + body +
                         " is not a union of boxes; use fcl or ccd_gjk");
      return std::make_unique<BoxChecker>(s, options);
    }
  }
  throw InputError("problem '" + name + "': unknown checker kind");
}

void Problem::write_obj(std::ostream& out) const {
  out << "# nncd problem " << name << ", space " << space << ", m = " << triangle_count() << "\n";
  if (hypercube) {
    const HypercubeWorld& w = *hypercube;
    out << "# hypercube: point robot in [0,1]^" << w.dimension << " from (0,...,0) to (1,...,1); obstacle ";
    if (!has_obstacle(w)) {
      out << "none (mu = 0)\n";
      return;
    }
    out << "[" << format_number(w.lower) << ", " << format_number(w.upper) << "]^" << w.dimension
        << "; shown over its first " << std::min(w.dimension, 3) << " axes";
    if (w.dimension < 3) out << " (a thin slab along the missing ones)";
    out << "\n";
    // Axes the space lacks get a thin extent so that the faces keep an area.
    Vec3 lo(w.lower, w.lower, w.lower), hi(w.upper, w.upper, w.upper);
    for (int i = w.dimension; i < 3; ++i) {
      lo[i] = -0.01;
      hi[i] = 0.01;
    }
    const TriangleMesh cube = box_mesh(lo, hi);
    nncd::write_obj(out, {{"world", &cube}});
    return;
  }
  const Scene& s = scene_of(*this);
  std::vector<TriangleMesh> placed(s.robots.size());
  std::vector<NamedMesh> meshes{{"world", &s.obstacles.mesh}};
  const bool posed = start.size() == static_cast<std::size_t>(s.state_size());
  for (int r = 0; r < s.robot_count(); ++r) {
    placed[r].append(s.robots[r].mesh, posed ? s.robot_pose(start.data(), r) : Eigen::Isometry3d::Identity());
    meshes.push_back({"robot" + std::to_string(r), &placed[r]});
  }
  out << (posed ? "# robots at the start state; " : "# robots at the identity (no start state); ") << s.robot_count()
      << " robot(s), bounds [" << format_number(s.bounds.min().x()) << ", " << format_number(s.bounds.max().x())
      << "] x [" << format_number(s.bounds.min().y()) << ", " << format_number(s.bounds.max().y()) << "]";
  if (s.pose == PoseKind::kSpatial)
    out << " x [" << format_number(s.bounds.min().z()) << ", " << format_number(s.bounds.max().z()) << "]";
  out << "\n";
  nncd::write_obj(out, meshes);
}

CheckerKind parse_checker_kind(const std::string& text) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  for (CheckerKind kind : {CheckerKind::kFcl, CheckerKind::kCcdGjk, CheckerKind::kCcdMpr, CheckerKind::kBox})
    if (lower == checker_kind_name(kind)) return kind;
  throw InputError("unknown checker '" + text + "'; accepted: fcl, ccd_gjk, ccd_mpr, box");
}

std::string checker_kind_name(CheckerKind kind) {
  switch (kind) {
    case CheckerKind::kFcl:
      return "fcl";
    case CheckerKind::kCcdGjk:
      return "ccd_gjk";
    case CheckerKind::kCcdMpr:
      return "ccd_mpr";
    case CheckerKind::kBox:
      return "box";
  }
  return "unknown";
}

}  // namespace nncd
