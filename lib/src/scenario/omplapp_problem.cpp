#include "nncd/scenario/omplapp_problem.hpp"

#include <filesystem>

#include "nncd/core/error.hpp"
#include "nncd/io/mesh_io.hpp"
#include "nncd/space/so2.hpp"

namespace nncd {
namespace {

TriangleMesh load_named_mesh(const OmplAppConfig& config, const std::string& base_dir, const std::string& name,
                             long long line, const char* role) {
  std::filesystem::path path(name);
  if (path.is_relative() && !base_dir.empty()) path = std::filesystem::path(base_dir) / path;
  try {
    return load_mesh(path.string());
  } catch (const InputError& e) {
    throw InputError(config.source + ":" + std::to_string(line) + ": " + role + " mesh '" + name + "': " + e.what());
  }
}

// The box of every vertex (scene::extractVertices feeds inferBounds all of
// them, not only those of triangles).
Eigen::AlignedBox3d vertex_box(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const Vec3& v : mesh.vertices) box.extend(v);
  return box;
}

std::vector<double> pose_state(const OmplAppPose& pose, int dimension) {
  if (dimension == 2) return {pose.position.x(), pose.position.y(), wrap_angle(pose.theta)};
  const Eigen::Quaterniond q = pose.rotation();
  return {pose.position.x(), pose.position.y(), pose.position.z(), q.x(), q.y(), q.z(), q.w()};
}

}  // namespace

Problem make_omplapp_problem(const OmplAppConfig& config, const std::string& base_dir) {
  const int dim = config.dimension;
  TriangleMesh robot = load_named_mesh(config, base_dir, config.robot, config.robot_line, "robot");
  const TriangleMesh world = load_named_mesh(config, base_dir, config.world, config.world_line, "world");

  // OMPL.app's robot centre, z kept in 2D (computeGeometrySpecification).
  Vec3 centre = robot.vertex_average();
  if (dim == 2) centre.z() = 0.0;
  robot.translate(-centre);

  Scene scene;
  scene.pose = dim == 2 ? PoseKind::kPlanar : PoseKind::kSpatial;
  scene.robots.emplace_back();
  scene.robots.back().add_mesh(robot);
  scene.obstacles.add_mesh(world);

  // AppBase::setup(): the given volume, or the world's vertex box; then grown
  // to hold the start and the goal.
  const Eigen::AlignedBox3d world_box = vertex_box(world);
  Eigen::AlignedBox3d bounds = world_box;
  if (config.volume) bounds = Eigen::AlignedBox3d(config.volume->min, config.volume->max);
  for (const OmplAppPose* p : {&config.start, &config.goal}) {
    const Vec3 at(p->position.x(), p->position.y(), dim == 3 ? p->position.z() : bounds.min().z());
    bounds.extend(at);
  }
  if (dim == 2) {  // z is not a coordinate of the state; keep the world's extent for export
    bounds.min().z() = world_box.min().z();
    bounds.max().z() = world_box.max().z();
  }
  static constexpr const char* kAxis[] = {"x", "y", "z"};
  for (int i = 0; i < dim; ++i)
    if (!(bounds.max()[i] > bounds.min()[i]))
      throw InputError(config.source + ":" + std::to_string(config.problem_line) +
                       ": the bounds inferred from the world, the start and the goal have no extent along " + kAxis[i] +
                       "; expected volume.min." + kAxis[i] + " / volume.max." + kAxis[i] + " keys");
  scene.bounds = bounds;

  Problem problem;
  problem.name = config.source;
  for (int i = 0; i < dim; ++i) {
    problem.lower.push_back(bounds.min()[i]);
    problem.upper.push_back(bounds.max()[i]);
  }
  problem.start = pose_state(config.start, dim);
  problem.goal = pose_state(config.goal, dim);
  problem.scene = std::move(scene);
  return problem;
}

Problem load_omplapp_problem(const std::string& cfg_path) {
  const OmplAppConfig config = parse_omplapp_cfg_file(cfg_path);
  return make_omplapp_problem(config, std::filesystem::path(cfg_path).parent_path().string());
}

}  // namespace nncd
