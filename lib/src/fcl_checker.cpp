#include "nncd/collision/fcl_checker.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <fcl/fcl.h>

#include "aabb_tree.hpp"
#include "check_order.hpp"
#include "nncd/collision/clearance_field.hpp"
#include "nncd/collision/sphere_tree.hpp"
#include "nncd/core/error.hpp"

namespace nncd {

namespace {

// The sphere trees stop this many levels below the root: deep enough that
// leaves are a few percent of the body, shallow enough that a pose near an
// obstacle gives up on the clearance test quickly.
constexpr int kSphereTreeDepth = 4;

// The world is cut into chunks of at most this many triangles, each its own
// BVH under an AABB tree: a robot meets FCL only for the chunks its box
// overlaps, and a small BVH is entered and left quickly.
constexpr std::size_t kChunkTriangles = 8;

// Vertices per robot surface part probed for the crossing test.
constexpr std::size_t kProbeVertices = 64;

// The clearance field's budget: 1M vertices, 2 MB, a core's L2 cache here.
constexpr double kFieldVertices = 1e6;

// Splits the triangles in [begin, end) at the median of their centroids
// along the longest side, until each part is small enough.
void split_chunks(const TriangleMesh& mesh, std::vector<std::uint32_t>& tris, std::size_t begin, std::size_t end,
                  std::vector<TriangleMesh>& out) {
  auto centroid = [&](std::uint32_t t) {
    const auto& v = mesh.triangles[t];
    return (mesh.vertices[v[0]] + mesh.vertices[v[1]] + mesh.vertices[v[2]]) / 3.0;
  };
  if (end - begin <= kChunkTriangles) {
    TriangleMesh chunk;
    std::vector<std::uint32_t> remap(mesh.vertices.size(), UINT32_MAX);
    for (std::size_t i = begin; i < end; ++i) {
      std::array<std::uint32_t, 3> t{};
      for (int k = 0; k < 3; ++k) {
        std::uint32_t& slot = remap[mesh.triangles[tris[i]][k]];
        if (slot == UINT32_MAX) {
          slot = static_cast<std::uint32_t>(chunk.vertices.size());
          chunk.vertices.push_back(mesh.vertices[mesh.triangles[tris[i]][k]]);
        }
        t[k] = slot;
      }
      chunk.triangles.push_back(t);
    }
    out.push_back(std::move(chunk));
    return;
  }
  Eigen::AlignedBox3d box;
  for (std::size_t i = begin; i < end; ++i) box.extend(centroid(tris[i]));
  int axis = 0;
  box.sizes().maxCoeff(&axis);
  const std::size_t mid = begin + (end - begin) / 2;
  std::nth_element(tris.begin() + static_cast<std::ptrdiff_t>(begin), tris.begin() + static_cast<std::ptrdiff_t>(mid),
                   tris.begin() + static_cast<std::ptrdiff_t>(end),
                   [&](std::uint32_t a, std::uint32_t b) { return centroid(a)[axis] < centroid(b)[axis]; });
  split_chunks(mesh, tris, begin, mid, out);
  split_chunks(mesh, tris, mid, end, out);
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
  int state_size = 0;
  double setup_seconds = 0.0;
};

namespace {

template <class BV>
class FclImpl final : public FclChecker::Impl {
 public:
  using Model = fcl::BVHModel<BV>;
  using CollisionNode = typename OrientedNodes<BV>::Collision;
  using DistanceNode = typename OrientedNodes<BV>::Distance;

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
    if (!scene.obstacles.mesh.empty()) {
      const TriangleMesh& world = scene.obstacles.mesh;
      std::vector<std::uint32_t> tris(world.triangles.size());
      for (std::uint32_t i = 0; i < tris.size(); ++i) tris[i] = i;
      std::vector<TriangleMesh> chunks;
      split_chunks(world, tris, 0, tris.size(), chunks);
      std::vector<detail::Aabb> boxes;
      for (const TriangleMesh& chunk : chunks) {
        chunks_.push_back(make_model<BV>(chunk));
        boxes.push_back(detail::Aabb::from(chunk.bounding_box()));
      }
      chunk_tree_.build(boxes);
    }
    for (const Geometry& robot : scene.robots) {
      const Eigen::AlignedBox3d box = robot.mesh.bounding_box();
      robot_centres_.push_back(box.center());
      robot_halves_.push_back(0.5 * box.sizes());
    }
    poses_.resize(scene.robots.size());

    if (options.clearance_field && !chunks_.empty()) {
      // The grid covers every place a robot point can be; its cells are a
      // twelfth of the smallest robot (so a robot near an obstacle still has
      // spheres the field can clear), coarser only past kFieldVertices.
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
      if (options.field_cells > 0) {
        spacing = region.sizes().maxCoeff() / options.field_cells;
      } else {
        const Vec3 size = region.sizes().array() + 2.0 * spacing;
        spacing = std::max(spacing, std::cbrt(size.prod() / kFieldVertices));
      }
      region.min().array() -= spacing;
      region.max().array() += spacing;
      const double cap = std::min(reach + margin_, 6.0 * spacing) + 2.0 * spacing;
      const int cells = static_cast<int>(std::ceil(region.sizes().maxCoeff() / spacing));
      field_ = shared_clearance_field(scene.obstacles.mesh, region, cells, cap);
      use_field_ = true;
      for (const Geometry& robot : scene.robots) parts_.push_back(surface_parts(robot.mesh));
    }
    request_.num_max_contacts = 1;
    request_.enable_contact = false;
  }

  bool valid(const double* state, CheckStats& stats) override {
    return detail::check_in_order(
        frame_, state, stats, [&](int r) { poses_[r] = frame_.robot_pose(state, r); },
        [&](int r) { return !chunks_.empty() && hits_world(r, stats); },
        [&](int i, int j) {
          if (trees_apart(i, j)) return false;
          ++stats.narrow_phase;
          return in_contact(*robots_[i], poses_[i], *robots_[j], poses_[j], 2.0 * margin_);
        });
  }

 private:
  // Robot r against the world: the field's verdict when it has one, else
  // FCL on the chunks near the robot.
  bool hits_world(int r, CheckStats& stats) {
    const Verdict verdict = use_field_ ? against_field(r) : Verdict::kUnknown;
    if (verdict == Verdict::kFree) {
      ++stats.certified_free;
      return false;
    }
    if (verdict == Verdict::kContact) {
      ++stats.certified_contact;
      return true;
    }
    return touches_world(r, stats);
  }
  // FCL on the chunks of the world that robot r's box (grown by the
  // margin) overlaps.
  bool touches_world(int r, CheckStats& stats) {
    const Eigen::Isometry3d& pose = poses_[r];
    const Vec3 centre = pose * robot_centres_[r];
    const Vec3 half = pose.linear().cwiseAbs() * robot_halves_[r];
    detail::Aabb query = detail::Aabb::from(Eigen::AlignedBox3d(centre - half, centre + half));
    query.inflate(margin_ + 1e-9 * (1.0 + centre.norm() + half.norm()));
    return chunk_tree_.any_of_overlapping(query, [&](std::uint32_t c) {
      ++stats.narrow_phase;
      return in_contact(*robots_[r], pose, *chunks_[c], kIdentity, margin_);
    });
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
  Verdict against_field(int r) const {
    const Eigen::Isometry3d& pose = poses_[r];
    // One lookup clears a robot far from everything.
    const SphereNode& root = trees_[r].root();
    if (field_->lower_bound(pose * root.centre) > root.radius + margin_) return Verdict::kFree;
    // Then the vertices: a handful of lookups proves most contacts.
    std::array<std::pair<bool, bool>, 64> sides{};  // (inside, outside) per part, for the first 64 parts
    for (std::size_t p = 0; p < parts_[r].size(); ++p) {
      bool inside = false, outside = false;
      for (const Vec3& v : parts_[r][p].vertices) {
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
        const double bound = field_->lower_bound(centre);
        if (bound > node.radius && node.touches_surface) {
          const ClearanceField::Side side = field_->side(centre);
          inside = inside || side == ClearanceField::Side::kInside;
          outside = outside || side == ClearanceField::Side::kOutside;
          if (inside && outside) return Verdict::kContact;
        }
        if (bound > node.radius + margin_) continue;
        if (node.child_count == 0) return Verdict::kUnknown;
        for (std::uint32_t c = 0; c < node.child_count; ++c) stack[top++] = node.first_child + c;
      }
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
    const double gap = 2.0 * margin_;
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

  bool in_contact(const Model& a, const Eigen::Isometry3d& ta, const Model& b, const Eigen::Isometry3d& tb,
                  double margin) {
    result_.clear();
    if constexpr (std::is_void_v<CollisionNode>) {
      fcl::collide(&a, ta, &b, tb, request_, result_);
    } else {
      CollisionNode node;
      fcl::detail::initialize(node, a, ta, b, tb, request_, result_);
      fcl::detail::collide(&node);
    }
    if (result_.isCollision()) return true;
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

  static inline const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

  Scene frame_;  // poses, bounds and robot count; no geometry
  std::vector<std::unique_ptr<Model>> robots_;
  std::vector<std::unique_ptr<Model>> chunks_;  // the world, in pieces
  detail::AabbTree chunk_tree_;
  std::vector<Vec3> robot_centres_, robot_halves_;  // each robot's box in its frame
  std::vector<SphereTree> trees_;
  std::vector<std::vector<SurfacePart>> parts_;  // per robot, per surface component
  std::shared_ptr<const ClearanceField> field_;  // shared by every checker of this world
  bool use_field_ = false;
  double margin_;
  std::vector<Eigen::Isometry3d> poses_;
  fcl::CollisionRequestd request_;
  fcl::CollisionResultd result_;
  fcl::DistanceRequestd distance_request_;
  fcl::DistanceResultd distance_result_;
};

std::unique_ptr<FclChecker::Impl> make_impl(const Scene& scene, const CheckerOptions& options) {
  switch (options.bv) {
    case BvKind::kOBBRSS: return std::make_unique<FclImpl<fcl::OBBRSSd>>(scene, options);
    case BvKind::kOBB: return std::make_unique<FclImpl<fcl::OBBd>>(scene, options);
    case BvKind::kRSS: return std::make_unique<FclImpl<fcl::RSSd>>(scene, options);
    case BvKind::kAABB: return std::make_unique<FclImpl<fcl::AABBd>>(scene, options);
    case BvKind::kKIOS: return std::make_unique<FclImpl<fcl::kIOSd>>(scene, options);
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

double FclChecker::setup_seconds() const { return impl_->setup_seconds; }

}  // namespace nncd
