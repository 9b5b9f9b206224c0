#include "nncd/collision/fcl_checker.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include <fcl/fcl.h>

#include "check_order.hpp"
#include "field_gate.hpp"
#include "nncd/collision/clearance_field.hpp"
#include "nncd/collision/sphere_tree.hpp"
#include "nncd/core/error.hpp"
#include "obb_collider.hpp"

namespace nncd {

namespace {

// The sphere trees stop this many levels below the root: deep enough that
// leaves are a few percent of the body, shallow enough that a pose near an
// obstacle gives up on the clearance test quickly.
constexpr int kSphereTreeDepth = 4;

// Robots of more surface parts than this skip the per-part contact proofs.
constexpr int kMaxSurfaceParts = 16;

// Vertices per robot surface part probed for the crossing test.
constexpr std::size_t kProbeVertices = 64;

// The clearance field's budget: 1M vertices, 2 MB, a core's L2 cache here.
constexpr double kFieldVertices = 1e6;

// The vertices the field may have so that its price stays bounded: building
// it may cost up to 0.3 s in all, or 40% of what FCL's own model building
// costs, whichever allows more (lazily built, it is paid for by then).
// Both costs are estimated from counts (per world triangle: about 5 us for
// FCL's OBBRSS build, 1.2 us for the field's exact band; 0.08 us per field
// vertex, measured on x86-64), so the choice, and with it every answer's
// path, is the same on every machine.
constexpr double kFclSecondsPerTriangle = 5e-6;
constexpr double kBandSecondsPerTriangle = 1.2e-6;
constexpr double kFieldSecondsPerVertex = 8e-8;

double field_vertex_budget(const TriangleMesh& world) {
  const double triangles = static_cast<double>(world.triangle_count());
  const double fcl_seconds = kFclSecondsPerTriangle * triangles;
  const double allowed = std::max(0.3 - fcl_seconds, 0.4 * fcl_seconds);
  return std::clamp((allowed - kBandSecondsPerTriangle * triangles) / kFieldSecondsPerVertex, 6.4e4, kFieldVertices);
}

// What building a field of `vertices` over `world` costs, in ns (the
// gate's unit), from the same constants.
double field_build_ns(const TriangleMesh& world, double vertices) {
  return 1e9 *
         (kBandSecondsPerTriangle * static_cast<double>(world.triangle_count()) + kFieldSecondsPerVertex * vertices);
}

template <class BV>
std::unique_ptr<fcl::BVHModel<BV>> make_model(const TriangleMesh& mesh) {
  auto model = std::make_unique<fcl::BVHModel<BV>>();
  std::vector<fcl::Vector3d> points(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size()));
  model->addSubModel(points, triangles);
  model->endModel();
  model->computeLocalAABB();
  return model;
}

// The traversal node FCL itself uses for two oriented-BV meshes; run
// directly, it skips fcl::collide()'s dispatch and solver set-up.
template <class BV>
struct OrientedNodes;
template <>
struct OrientedNodes<fcl::OBBRSSd> {
  using Collision = fcl::detail::MeshCollisionTraversalNodeOBBRSS<double>;
  using Distance = fcl::detail::MeshDistanceTraversalNodeOBBRSS<double>;
};
template <>
struct OrientedNodes<fcl::OBBd> {
  using Collision = fcl::detail::MeshCollisionTraversalNodeOBB<double>;
  using Distance = void;
};
template <>
struct OrientedNodes<fcl::RSSd> {
  using Collision = fcl::detail::MeshCollisionTraversalNodeRSS<double>;
  using Distance = fcl::detail::MeshDistanceTraversalNodeRSS<double>;
};
template <>
struct OrientedNodes<fcl::kIOSd> {
  using Collision = fcl::detail::MeshCollisionTraversalNodekIOS<double>;
  using Distance = fcl::detail::MeshDistanceTraversalNodekIOS<double>;
};
template <>
struct OrientedNodes<fcl::AABBd> {
  using Collision = void;  // FCL copies both models per call for AABB: use fcl::collide()
  using Distance = void;
};

}  // namespace

struct FclChecker::Impl {
  virtual ~Impl() = default;
  virtual bool valid(const double* state, CheckStats& stats) = 0;
  virtual bool takes_margins() const = 0;
  virtual void set_margins(const double* margins) = 0;
  int state_size = 0;
  double setup_seconds = 0.0;
  double field_seconds = 0.0;  // building the clearance field, wherever it happened
  virtual bool field_built() const = 0;
  virtual std::size_t start_cut_bytes() const = 0;
};

namespace {

template <class BV>
class FclImpl final : public FclChecker::Impl {
 public:
  using Model = fcl::BVHModel<BV>;
  using CollisionNode = typename OrientedNodes<BV>::Collision;
  using DistanceNode = typename OrientedNodes<BV>::Distance;
  static constexpr bool kOriented = std::is_same_v<BV, fcl::OBBRSSd> || std::is_same_v<BV, fcl::OBBd>;

  FclImpl(const Scene& scene, const CheckerOptions& options) : margin_(options.margin) {
    if (!(margin_ >= 0.0) || !std::isfinite(margin_)) throw InputError("fcl checker: margin must be >= 0");
    if (margin_ > 0.0 && std::is_void_v<DistanceNode>)
      throw InputError("fcl checker: a margin needs distance queries, which FCL has for OBBRSS, RSS and kIOS only");
    frame_.pose = scene.pose;
    frame_.bounds = scene.bounds;
    frame_.robot_robot = scene.robot_robot;
    frame_.robots.resize(scene.robots.size());
    state_size = scene.state_size();

    double reach = 0.0;  // farthest robot point from its reference point
    for (std::size_t r = 0; r < scene.robots.size(); ++r) {
      const TriangleMesh& mesh = scene.robots[r].mesh;
      if (mesh.empty()) throw InputError("fcl checker: robot " + std::to_string(r) + " has no triangles");
      robots_.push_back(make_model<BV>(mesh));
      trees_.emplace_back(mesh, kSphereTreeDepth);
      reach = std::max(reach, mesh.radius_about(Vec3::Zero()));
    }
    if (!scene.obstacles.mesh.empty()) world_ = make_model<BV>(scene.obstacles.mesh);
    if constexpr (kOriented) {
      for (const auto& robot : robots_) robot_boxes_.push_back(hierarchy_of(*robot));
      if (world_) {
        world_boxes_ = hierarchy_of(*world_);
        for (std::size_t r = 0; r < robot_boxes_.size(); ++r)
          world_colliders_.emplace_back(robot_boxes_[r], world_boxes_, start_cut_grid(r));
      }
      pair_colliders_.resize(robots_.size());
      for (std::size_t i = 0; i < robots_.size(); ++i)
        for (std::size_t j = i + 1; j < robots_.size(); ++j)
          pair_colliders_[i].emplace_back(robot_boxes_[i], robot_boxes_[j]);
    }
    poses_.resize(scene.robots.size());
    gates_.resize(scene.robots.size());
    margins_.assign(scene.robots.size(), margin_);

    if (options.clearance_field != ClearanceFieldMode::kOff && world_) {
      plan_field(scene, reach, options.field_cells);
      for (const Geometry& robot : scene.robots) parts_.push_back(surface_parts(robot.mesh));
      if (options.clearance_field == ClearanceFieldMode::kOn) build_field();
    }
    request_.num_max_contacts = 1;
    request_.enable_contact = false;
  }

  bool field_built() const override { return use_field_; }

  std::size_t start_cut_bytes() const override {
    std::size_t bytes = 0;
    for (std::size_t r = 0; r < grids_.size(); ++r)
      if (grids_[r] && std::find(grids_.begin(), grids_.begin() + r, grids_[r]) == grids_.begin() + r)
        bytes += grids_[r]->bytes();  // a shared grid once
    return bytes;
  }

  bool takes_margins() const override { return !std::is_void_v<DistanceNode>; }

  // Per-robot margins for the calls that follow. The field was planned for
  // the construction margin: a larger one only clears less by the field
  // (its bounds stay lower bounds), never a wrong answer.
  void set_margins(const double* margins) override {
    if (!takes_margins())
      throw std::logic_error("fcl checker: per-robot margins need distance queries (OBBRSS, RSS or kIOS)");
    for (std::size_t r = 0; r < margins_.size(); ++r) margins_[r] = margins ? margins[r] : margin_;
  }

  bool valid(const double* state, CheckStats& stats) override {
    return detail::check_in_order(
        frame_, state, stats, [&](int r) { poses_[r] = frame_.robot_pose(state, r); },
        [&](int r) { return world_ && hits_world(r, stats); },
        [&](int i, int j) {
          if (trees_apart(i, j)) return false;
          ++stats.narrow_phase;
          return counted_contact(i, j, margins_[i] + margins_[j], stats);
        });
  }

 private:
  // Robot r against the world: the field's verdict when it has one, else
  // FCL's traversal.
  bool hits_world(int r, CheckStats& stats) {
    Verdict verdict = Verdict::kUnknown;
    if (use_field_ && gates_[r].open()) {
      std::uint64_t lookups = 0;
      verdict = against_field(r, lookups);
      stats.field_lookups += lookups;
      if (gates_[r].tested(lookups, verdict != Verdict::kUnknown)) {
        // What the traversal would have cost here, for the gate only: it
        // gives the field's answer (both are exact) and counts nowhere else.
        detail::TraversalCounts counts;
        in_contact(r, -1, margins_[r], counts);
        gates_[r].measured(counts.sphere_rejects, counts.box_tests, counts.triangle_tests);
      }
    }
    if (verdict == Verdict::kFree) {
      ++stats.certified_free;
      return false;
    }
    if (verdict == Verdict::kContact) {
      ++stats.certified_contact;
      return true;
    }
    ++stats.narrow_phase;
    detail::TraversalCounts counts;
    const bool touch = in_contact(r, -1, margins_[r], counts);
    add_counts(counts, stats);
    paid_traversal(counts);
    return touch;
  }

  // The field this checker would use, and what building it costs. The grid
  // covers every place a robot point can be; its cells are a twelfth of the
  // smallest robot (so a robot near an obstacle still has spheres the field
  // can clear), coarser only past the vertex budget.
  void plan_field(const Scene& scene, double reach, int field_cells) {
    FieldPlan plan;
    double smallest = std::numeric_limits<double>::infinity();
    Eigen::AlignedBox3d robot_z;
    for (const Geometry& robot : scene.robots) {
      smallest = std::min(smallest, robot.mesh.bounding_box().sizes().maxCoeff());
      robot_z.extend(robot.mesh.bounding_box());
    }
    Eigen::AlignedBox3d region = scene.bounds;
    region.min().array() -= reach + margin_;
    region.max().array() += reach + margin_;
    if (scene.pose == PoseKind::kPlanar) {  // bodies stay at their own heights
      region.min().z() = robot_z.min().z() - margin_;
      region.max().z() = robot_z.max().z() + margin_;
    }
    double spacing = smallest / 12.0;
    if (field_cells > 0) {
      spacing = region.sizes().maxCoeff() / field_cells;
    } else {
      const Vec3 size = region.sizes().array() + 2.0 * spacing;
      spacing = std::max(spacing, std::cbrt(size.prod() / field_vertex_budget(scene.obstacles.mesh)));
    }
    region.min().array() -= spacing;
    region.max().array() += spacing;
    plan.region = region;
    // Far bounds are cheap (clearance_field.hpp): cap at the robot's reach,
    // so that one lookup can clear a whole robot.
    plan.cap = reach + margin_ + 2.0 * spacing;
    plan.cells = static_cast<int>(std::ceil(region.sizes().maxCoeff() / spacing));
    const Vec3 dims = (region.sizes() / spacing).array().ceil() + 1.0;
    plan.cost = field_build_ns(scene.obstacles.mesh, dims.prod());
    plan.world = scene.obstacles.mesh;
    field_plan_ = std::move(plan);
  }

  void build_field() {
    const auto start = std::chrono::steady_clock::now();
    field_ = shared_clearance_field(field_plan_->world, field_plan_->region, field_plan_->cells, field_plan_->cap);
    field_plan_.reset();
    use_field_ = true;
    field_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  // A traversal of robot r against the world ran: under a lazy field, it
  // counts towards the field's price (in the gate's weights, about ns).
  void paid_traversal(const detail::TraversalCounts& counts) {
    if (!field_plan_) return;
    traversals_cost_ += detail::FieldGate::cost(counts.sphere_rejects, counts.box_tests, counts.triangle_tests);
    if (traversals_cost_ >= field_plan_->cost) build_field();
  }

  enum class Verdict { kFree, kContact, kUnknown };

  // What the field proves about robot r and the world, part by part (a
  // part is a connected component of its surface):
  //  - free, when every leaf-or-cleared sphere of every part is farther
  //    from the world than its radius plus the margin;
  //  - contact, when one part has a sphere holding a surface point wholly
  //    inside a closed part of the world and another wholly outside, or
  //    failing that a vertex surely inside and one surely outside: its
  //    surface then crosses the world's.
  Verdict against_field(int r, std::uint64_t& lookups) const {
    const Eigen::Isometry3d& pose = poses_[r];
    const double margin = margins_[r];
    // One lookup clears a robot far from everything.
    const SphereNode& root = trees_[r].root();
    ++lookups;
    if (field_->lower_bound(pose * root.centre) > root.radius + margin) return Verdict::kFree;
    if (parts_[r].empty()) return clear_by_tree(trees_[r], pose, margin, lookups);
    // Then the vertices: a handful of lookups proves most contacts.
    std::array<std::pair<bool, bool>, 64> sides{};  // (inside, outside) per part, for the first 64 parts
    for (std::size_t p = 0; p < parts_[r].size(); ++p) {
      bool inside = false, outside = false;
      for (const Vec3& v : parts_[r][p].vertices) {
        ++lookups;
        const ClearanceField::Side side = field_->side(pose * v);
        inside = inside || side == ClearanceField::Side::kInside;
        outside = outside || side == ClearanceField::Side::kOutside;
        if (inside && outside) return Verdict::kContact;
      }
      if (p < sides.size()) sides[p] = {inside, outside};
    }
    // Then the spheres, stopping at the first leaf the field cannot clear;
    // spheres on the way that lie wholly on one side may still prove contact.
    for (std::size_t p = 0; p < parts_[r].size(); ++p) {
      auto [inside, outside] = p < sides.size() ? sides[p] : std::pair{false, false};
      const SphereTree& tree = parts_[r][p].tree;
      std::array<std::uint32_t, 8 * kSphereTreeDepth + 2> stack;
      std::size_t top = 0;
      stack[top++] = 0;
      while (top > 0) {
        const SphereNode& node = tree.node(stack[--top]);
        const Vec3 centre = pose * node.centre;
        ++lookups;
        const double bound = field_->lower_bound(centre);
        if (bound > node.radius && node.touches_surface) {
          const ClearanceField::Side side = field_->side(centre);
          inside = inside || side == ClearanceField::Side::kInside;
          outside = outside || side == ClearanceField::Side::kOutside;
          if (inside && outside) return Verdict::kContact;
        }
        if (bound > node.radius + margin) continue;
        if (node.child_count == 0) return Verdict::kUnknown;
        for (std::uint32_t c = 0; c < node.child_count; ++c) stack[top++] = node.first_child + c;
      }
    }
    return Verdict::kFree;
  }

  // Free when every leaf-or-cleared sphere of `tree` clears the field;
  // unknown at the first leaf that does not.
  Verdict clear_by_tree(const SphereTree& tree, const Eigen::Isometry3d& pose, double margin,
                        std::uint64_t& lookups) const {
    std::array<std::uint32_t, 8 * kSphereTreeDepth + 2> stack;
    std::size_t top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const SphereNode& node = tree.node(stack[--top]);
      ++lookups;
      if (field_->lower_bound(pose * node.centre) > node.radius + margin) continue;
      if (node.child_count == 0) return Verdict::kUnknown;
      for (std::uint32_t c = 0; c < node.child_count; ++c) stack[top++] = node.first_child + c;
    }
    return Verdict::kFree;
  }

  // A connected component of a robot's surface, for against_field().
  struct SurfacePart {
    SphereTree tree;
    std::vector<Vec3> vertices;
  };

  static std::vector<SurfacePart> surface_parts(const TriangleMesh& mesh) {
    std::vector<int> component;
    const int count = mesh_components(mesh, component);
    // A robot of many parts (a CAD export: hundreds of separate pieces) is
    // cleared by its whole-body tree instead: per-part probes would cost
    // more lookups than the traversal they may save.
    if (count > kMaxSurfaceParts) return {};
    std::vector<TriangleMesh> meshes(static_cast<std::size_t>(count));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      TriangleMesh& part = meshes[component[t]];
      const auto base = static_cast<std::uint32_t>(part.vertices.size());
      for (std::uint32_t v : mesh.triangles[t]) part.vertices.push_back(mesh.vertices[v]);
      part.triangles.push_back({base, base + 1, base + 2});
    }
    std::vector<SurfacePart> out;
    for (const TriangleMesh& part : meshes) out.push_back({SphereTree(part, kSphereTreeDepth), {}});
    // Each vertex once: vertices are what pokes into obstacles first.
    std::vector<bool> seen(mesh.vertices.size(), false);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      for (std::uint32_t v : mesh.triangles[t])
        if (!seen[v]) {
          seen[v] = true;
          out[component[t]].vertices.push_back(mesh.vertices[v]);
        }
    // A detailed mesh probes an evenly spread subset: the test is a shortcut,
    // and the exact narrow phase follows whenever it does not decide.
    for (SurfacePart& part : out)
      if (part.vertices.size() > kProbeVertices) {
        std::vector<Vec3> kept;
        const double stride = double(part.vertices.size()) / kProbeVertices;
        for (std::size_t i = 0; i < kProbeVertices; ++i) kept.push_back(part.vertices[std::size_t(i * stride)]);
        part.vertices = std::move(kept);
      }
    return out;
  }

  // Whether robots i and j are apart by their sphere trees (both descend
  // until every pair of overlapping spheres is resolved, or give up).
  bool trees_apart(int i, int j) {
    const SphereTree &a = trees_[i], &b = trees_[j];
    const double gap = margins_[i] + margins_[j];
    std::array<std::pair<std::uint32_t, std::uint32_t>, 256> stack;
    std::size_t top = 0;
    stack[top++] = {0, 0};
    while (top > 0) {
      const auto [ia, ib] = stack[--top];
      const SphereNode &na = a.node(ia), &nb = b.node(ib);
      const Vec3 ca = poses_[i] * na.centre, cb = poses_[j] * nb.centre;
      const double reach = na.radius + nb.radius + gap;
      if ((ca - cb).squaredNorm() > reach * reach * (1.0 + 1e-12)) continue;
      if (na.child_count == 0 && nb.child_count == 0) return false;
      // Open the larger sphere (or the only one that has children).
      const bool open_a = nb.child_count == 0 || (na.child_count > 0 && na.radius >= nb.radius);
      const SphereNode& open = open_a ? na : nb;
      if (top + open.child_count > stack.size()) return false;
      for (std::uint32_t c = 0; c < open.child_count; ++c)
        stack[top++] = open_a ? std::pair{open.first_child + c, ib} : std::pair{ia, open.first_child + c};
    }
    return true;
  }

  // Robot i against robot j (j >= 0) or against the world (j < 0): FCL's
  // answer, and with margin > 0 FCL's distance against it.
  // in_contact() with its traversal's counts added to the checker's.
  bool counted_contact(int i, int j, double margin, CheckStats& stats) {
    detail::TraversalCounts counts;
    const bool touch = in_contact(i, j, margin, counts);
    add_counts(counts, stats);
    return touch;
  }

  static void add_counts(const detail::TraversalCounts& counts, CheckStats& stats) {
    stats.sphere_rejects += counts.sphere_rejects;
    stats.box_tests += counts.box_tests;
    stats.triangle_tests += counts.triangle_tests;
  }

  bool in_contact(int i, int j, double margin, detail::TraversalCounts& counts) {
    const Model& a = *robots_[i];
    const Model& b = j < 0 ? *world_ : *robots_[j];
    const Eigen::Isometry3d& ta = poses_[i];
    const Eigen::Isometry3d& tb = j < 0 ? kIdentity : poses_[j];
    if constexpr (kOriented) {
      detail::ObbCollider& collider = j < 0 ? world_colliders_[i] : pair_colliders_[i][j - i - 1];
      if (collider.collide(ta, tb, counts)) return true;
    } else {
      result_.clear();
      if constexpr (std::is_void_v<CollisionNode>) {
        fcl::collide(&a, ta, &b, tb, request_, result_);
      } else {
        CollisionNode node;
        fcl::detail::initialize(node, a, ta, b, tb, request_, result_);
        fcl::detail::collide(&node);
      }
      if (result_.isCollision()) return true;
    }
    if (margin <= 0.0) return false;
    if constexpr (!std::is_void_v<DistanceNode>) {
      distance_result_.clear();
      DistanceNode node;
      fcl::detail::initialize(node, a, ta, b, tb, distance_request_, distance_result_);
      fcl::detail::distance(&node);
      return distance_result_.min_distance <= margin;
    }
    return false;
  }

  // The world's start-cut grid for robot r (obb_collider.hpp): the one of an
  // earlier robot whose root has the same radius, size and scale when there
  // is one (copies of one robot, as the multi-robot scenes have), since the
  // grid depends on nothing else of the robot.
  std::shared_ptr<const detail::CutGrid> start_cut_grid(std::size_t r) {
    const detail::ObbHierarchy& robot = robot_boxes_[r];
    for (std::size_t q = 0; q < r; ++q) {
      const detail::ObbHierarchy& other = robot_boxes_[q];
      if (other.spheres[0].radius == robot.spheres[0].radius && other.boxes[0].size == robot.boxes[0].size &&
          other.scale == robot.scale) {
        grids_.push_back(grids_[q]);
        return grids_.back();
      }
    }
    std::optional<detail::CutGrid> grid =
        detail::CutGrid::build(robot, world_boxes_, detail::ObbCollider::sphere_slack(robot, world_boxes_));
    grids_.push_back(grid ? std::make_shared<const detail::CutGrid>(std::move(*grid)) : nullptr);
    return grids_.back();
  }

  // FCL's hierarchy as the collider reads it.
  static detail::ObbHierarchy hierarchy_of(const Model& model) {
    detail::ObbHierarchy out;
    out.spheres.resize(static_cast<std::size_t>(model.getNumBVs()));
    out.boxes.resize(static_cast<std::size_t>(model.getNumBVs()));
    for (int i = 0; i < model.getNumBVs(); ++i) {
      const fcl::BVNode<BV>& node = model.getBV(i);
      const fcl::OBBd& box = obb_of(node.bv);
      detail::ObbHierarchy::Sphere& sphere = out.spheres[static_cast<std::size_t>(i)];
      sphere.centre = box.To;
      sphere.radius = box.extent.norm();
      detail::ObbHierarchy::Box& n = out.boxes[static_cast<std::size_t>(i)];
      n.axis = box.axis;
      n.extent = box.extent;
      n.size = box.size();
      n.first_child = node.first_child;
    }
    out.triangles.resize(static_cast<std::size_t>(model.num_tris));
    for (int t = 0; t < model.num_tris; ++t)
      for (int k = 0; k < 3; ++k) {
        const Vec3& v = model.vertices[model.tri_indices[t][k]];
        out.triangles[static_cast<std::size_t>(t)][k] = v;
        out.scale = std::max(out.scale, v.cwiseAbs().maxCoeff());
      }
    return out;
  }
  static const fcl::OBBd& obb_of(const fcl::OBBRSSd& bv) { return bv.obb; }
  static const fcl::OBBd& obb_of(const fcl::OBBd& bv) { return bv; }
  template <class Other>
  static const fcl::OBBd& obb_of(const Other&) {
    throw std::logic_error("fcl checker: no oriented box in this bounding volume");
  }

  static inline const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

  Scene frame_;  // poses, bounds and robot count; no geometry
  std::vector<std::unique_ptr<Model>> robots_;
  std::unique_ptr<Model> world_;  // null for an empty world
  // The oriented-box bounding volumes (OBBRSS, OBB) run FCL's traversal
  // through the collider (obb_collider.hpp); the others through FCL.
  std::vector<detail::ObbHierarchy> robot_boxes_;
  detail::ObbHierarchy world_boxes_;
  std::vector<std::shared_ptr<const detail::CutGrid>> grids_;     // per robot, shared where robots' roots agree
  std::vector<detail::ObbCollider> world_colliders_;              // per robot
  std::vector<std::vector<detail::ObbCollider>> pair_colliders_;  // [i][j - i - 1]
  std::vector<SphereTree> trees_;
  std::vector<std::vector<SurfacePart>> parts_;  // per robot, per surface component
  std::shared_ptr<const ClearanceField> field_;  // shared by every checker of this world
  bool use_field_ = false;
  // The field not built yet (lazy): what it will be, and its estimated price.
  struct FieldPlan {
    TriangleMesh world;  // a copy: the scene is not kept
    Eigen::AlignedBox3d region;
    int cells = 0;
    double cap = 0.0;
    double cost = 0.0;  // ns, as field_build_ns()
  };
  std::optional<FieldPlan> field_plan_;
  double traversals_cost_ = 0.0;          // world traversals so far, in FieldGate's weights
  std::vector<detail::FieldGate> gates_;  // per robot: whether its clearance test pays
  double margin_;                         // the construction margin
  std::vector<double> margins_;           // per robot: the margin of the calls now (set_margins)
  std::vector<Eigen::Isometry3d> poses_;
  fcl::CollisionRequestd request_;
  fcl::CollisionResultd result_;
  fcl::DistanceRequestd distance_request_;
  fcl::DistanceResultd distance_result_;
};

std::unique_ptr<FclChecker::Impl> make_impl(const Scene& scene, const CheckerOptions& options) {
  switch (options.bv) {
    case BvKind::kOBBRSS:
      return std::make_unique<FclImpl<fcl::OBBRSSd>>(scene, options);
    case BvKind::kOBB:
      return std::make_unique<FclImpl<fcl::OBBd>>(scene, options);
    case BvKind::kRSS:
      return std::make_unique<FclImpl<fcl::RSSd>>(scene, options);
    case BvKind::kAABB:
      return std::make_unique<FclImpl<fcl::AABBd>>(scene, options);
    case BvKind::kKIOS:
      return std::make_unique<FclImpl<fcl::kIOSd>>(scene, options);
  }
  throw InputError("fcl checker: unknown bounding volume");
}

}  // namespace

FclChecker::FclChecker(const Scene& scene, const CheckerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  impl_ = make_impl(scene, options);
  impl_->setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

FclChecker::~FclChecker() = default;

int FclChecker::state_size() const { return impl_->state_size; }

bool FclChecker::valid(const double* state) { return impl_->valid(state, stats_); }

bool FclChecker::takes_robot_margins() const { return impl_->takes_margins(); }

void FclChecker::set_robot_margins(const double* margins) { impl_->set_margins(margins); }

double FclChecker::setup_seconds() const { return impl_->setup_seconds; }

double FclChecker::field_seconds() const { return impl_->field_seconds; }

bool FclChecker::field_built() const { return impl_->field_built(); }

std::size_t FclChecker::start_cut_bytes() const { return impl_->start_cut_bytes(); }

}  // namespace nncd
