// Problem: m, its checker by name, OBJ export.

#include "nncd/scenario/problem.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string>

#include "nncd/collision/checker_registry.hpp"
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

}  // namespace

std::size_t Problem::triangle_count() const {
  if (hypercube) return has_obstacle(*hypercube) ? 2 * static_cast<std::size_t>(hypercube->dimension) : 0;
  return scene ? scene->triangle_count() : 0;
}

int Problem::state_size() const {
  if (hypercube) return hypercube->dimension;
  return scene ? scene->state_size() : 0;
}

Problem::Box Problem::robot_box(int robot) const {
  if (robot_bounds.empty()) return Box{lower, upper};
  if (robot < 0 || static_cast<std::size_t>(robot) >= robot_bounds.size())
    throw std::out_of_range("problem '" + name + "': no robot " + std::to_string(robot) + " (it has " +
                            std::to_string(robot_bounds.size()) + " robot boxes)");
  return robot_bounds[static_cast<std::size_t>(robot)];
}

std::string Problem::space() const {
  if (hypercube) return std::string("R").append(std::to_string(hypercube->dimension));  // not "R" + ...: GCC -Wrestrict
  return scene_of(*this).space_spec();
}

std::unique_ptr<Checker> Problem::make_checker(std::string_view checker, const CheckerOptions& options) const {
  if (hypercube) return nncd::make_checker(checker, *hypercube, options, name);
  return nncd::make_checker(checker, scene_of(*this), options, name);
}

std::string Problem::default_checker() const { return nncd::default_checker(hypercube.has_value()); }

void Problem::write_obj(std::ostream& out) const {
  out << "# nncd problem " << name << ", space " << space() << ", m = " << triangle_count() << "\n";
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

}  // namespace nncd
