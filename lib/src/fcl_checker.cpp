#include "nncd/collision/fcl_checker.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include <fcl/fcl.h>

#include "nncd/collision/clearance_field.hpp"
#include "nncd/collision/sphere_tree.hpp"
#include "nncd/core/error.hpp"

namespace nncd {

namespace {

// The sphere trees stop this many levels below the root: deep enough that
// leaves are a few percent of the body, shallow enough that a pose near an
// obstacle gives up on the clearance test quickly.
constexpr int kSphereTreeDepth = 4;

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
    if (!scene.obstacles.mesh.empty()) world_ = make_model<BV>(scene.obstacles.mesh);
    poses_.resize(scene.robots.size());

    if (options.clearance_field && world_ && options.field_cells > 0) {
      Eigen::AlignedBox3d region = scene.bounds;
      if (scene.pose == PoseKind::kPlanar) {
        region.min().z() = 0.0;
        region.max().z() = 0.0;
      }
      const double longest = std::max(region.sizes().maxCoeff(), 2.0 * reach);
      const double spacing = longest / options.field_cells;
      const double cap = std::min(reach + margin_, 6.0 * spacing) + 2.0 * spacing;
      region.min().array() -= reach + margin_ + spacing;
      region.max().array() += reach + margin_ + spacing;
      field_ = ClearanceField(scene.obstacles.mesh, region, options.field_cells, cap);
      use_field_ = true;
    }
    request_.num_max_contacts = 1;
    request_.enable_contact = false;
  }

  bool valid(const double* state, CheckStats& stats) override {
    ++stats.calls;
    if (!frame_.within_bounds(state)) {
      ++stats.out_of_bounds;
      ++stats.invalid;
      return false;
    }
    const int robots = frame_.robot_count();
    for (int r = 0; r < robots; ++r) poses_[r] = frame_.robot_pose(state, r);

    if (world_) {
      for (int r = 0; r < robots; ++r) {
        if (use_field_ && clears_world(r)) {
          ++stats.certified_free;
          continue;
        }
        ++stats.narrow_phase;
        if (in_contact(*robots_[r], poses_[r], *world_, kIdentity, margin_)) {
          ++stats.invalid;
          return false;
        }
      }
    }
    if (frame_.robot_robot) {
      for (int i = 0; i < robots; ++i)
        for (int j = i + 1; j < robots; ++j) {
          if (trees_apart(i, j)) continue;
          ++stats.narrow_phase;
          if (in_contact(*robots_[i], poses_[i], *robots_[j], poses_[j], 2.0 * margin_)) {
            ++stats.invalid;
            return false;
          }
        }
    }
    return true;
  }

 private:
  // Whether every sphere of robot r's tree down to some cleared node is
  // farther from the world than its radius plus the margin.
  bool clears_world(int r) {
    const SphereTree& tree = trees_[r];
    const Eigen::Isometry3d& pose = poses_[r];
    std::array<std::uint32_t, 8 * kSphereTreeDepth + 2> stack;
    std::size_t top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const SphereNode& node = tree.node(stack[--top]);
      if (field_.lower_bound(pose * node.centre) > node.radius + margin_) continue;
      if (node.child_count == 0) return false;
      for (std::uint32_t c = 0; c < node.child_count; ++c) stack[top++] = node.first_child + c;
    }
    return true;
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
  std::unique_ptr<Model> world_;
  std::vector<SphereTree> trees_;
  ClearanceField field_;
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
