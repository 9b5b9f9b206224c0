#pragma once
// What a grid can tell for sure about a point's relation to a fixed triangle
// set (the world), without a triangle test:
//  - a lower bound on its distance to the triangles: the exact distance at
//    the nearest grid vertex (capped) minus the distance to that vertex (the
//    distance to a set is 1-Lipschitz);
//  - whether it is surely inside or surely outside the world's closed parts
//    (its watertight connected components), when the vertex's side is known
//    and the vertex is farther from every triangle than from the point.
// A robot whose spheres all clear the field touches no triangle; a robot
// surface with one point surely inside a closed part and one surely outside
// crosses that part's surface. Both bounds are exact, so the answers they
// give are the narrow phase's.

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "nncd/collision/mesh.hpp"

namespace nncd {

class ClearanceField {
 public:
  enum class Side : std::int8_t { kInside = -1, kUnknown = 0, kOutside = 1 };

  /// An empty field: lower_bound() is 0 everywhere, every side unknown.
  ClearanceField() = default;

  /// Samples `world` on a grid over `region` with about `cells` cells along
  /// its longest side. Distances are exact within two cells of the surface
  /// (one, where two would cost more than 4M point-triangle tests);
  /// beyond, a lower bound at most a cell diagonal below the distance (from
  /// a distance transform), and `cap` beyond `cap`. Set-up is
  /// O(triangles + vertices) with a small constant, whatever `cap`; memory
  /// is 2 bytes a vertex (14 bytes a vertex while building). A world with
  /// no triangles is +infinity away from everything, and everything is
  /// outside it.
  ClearanceField(const TriangleMesh& world, const Eigen::AlignedBox3d& region, int cells, double cap);

  /// A number <= the distance from `p` to the nearest triangle.
  double lower_bound(const Vec3& p) const {
    if (empty_world_) return kFar;
    if (values_.empty()) return 0.0;
    double gap;
    const double v = at(p, gap);
    return std::abs(v) - gap - slack_;
  }

  /// kInside (kOutside) only when `p` is surely inside (outside) every
  /// closed part of the world it could be in.
  Side side(const Vec3& p) const {
    if (empty_world_) return Side::kOutside;
    if (values_.empty() || !has_solids_) return Side::kUnknown;
    double gap;
    const double v = at(p, gap);
    if (std::abs(v) - gap - slack_ <= 0.0) return Side::kUnknown;
    return v < 0 ? Side::kInside : Side::kOutside;
  }

  /// Whether some part of the world is closed (so side() can answer).
  bool has_solids() const { return has_solids_ || empty_world_; }
  double spacing() const { return spacing_; }
  double cap() const { return cap_; }
  std::size_t vertex_count() const { return values_.size(); }

  static constexpr double kFar = 1e300;

 private:
  // The value at the grid vertex nearest to p, and the distance to it.
  double at(const Vec3& p, double& gap) const {
    std::size_t index = 0, stride = 1;
    double gap2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double u = (p[a] - origin_[a]) * inv_spacing_;
      int i = static_cast<int>(u + 0.5);
      i = i < 0 ? 0 : (i >= dims_[a] ? dims_[a] - 1 : i);
      if (!(u > -1e9 && u < 1e9)) i = 0;  // NaN or far away: any vertex is a valid anchor
      const double d = p[a] - (origin_[a] + i * spacing_);
      gap2 += d * d;
      index += static_cast<std::size_t>(i) * stride;
      stride *= static_cast<std::size_t>(dims_[a]);
    }
    gap = std::sqrt(gap2);
    return values_[index] * unit_;
  }

  // Distance to the triangles in units of unit_ = cap / 32767, negative
  // inside a closed part, magnitudes rounded down: two bytes a vertex, so
  // that a field of a million vertices stays in a core's cache (a lookup
  // that misses it costs more than the narrow phase it saves).
  std::vector<std::int16_t> values_;
  double unit_ = 0.0;
  Vec3 origin_ = Vec3::Zero();
  double spacing_ = 0.0, inv_spacing_ = 0.0, cap_ = 0.0, slack_ = 0.0;
  int dims_[3] = {0, 0, 0};
  bool empty_world_ = false;
  bool has_solids_ = false;
};

/// The field ClearanceField(world, region, cells, cap) would build, built
/// once per process and shared: every checker of one world (FCL's bounding
/// volumes, margins, the robot counts of a scenario, a test's many checkers)
/// asks for the same field, and building one costs more than thousands of
/// CD calls. Keyed by the mesh's contents (not its address) and the
/// parameters; the most recent few fields are kept. Thread-safe.
std::shared_ptr<const ClearanceField> shared_clearance_field(const TriangleMesh& world,
                                                             const Eigen::AlignedBox3d& region, int cells, double cap);

/// Forgets every field shared_clearance_field() keeps (a set-up benchmark
/// measures the build, not the lookup).
void clear_shared_clearance_fields();

/// Euclidean distance from `p` to the triangle (a, b, c) (closed, any shape,
/// degenerate ones included).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Connected components of a mesh's triangles (through shared vertices),
/// as a component index per triangle; returns the number of components.
int mesh_components(const TriangleMesh& mesh, std::vector<int>& component);

/// Whether the triangles of each component (of `count`, as mesh_components
/// labels them) form a closed surface: every edge shared by exactly two
/// triangles of it, none degenerate. O(m log m) for m triangles.
std::vector<bool> closed_components(const TriangleMesh& mesh, const std::vector<int>& component, int count);

}  // namespace nncd
