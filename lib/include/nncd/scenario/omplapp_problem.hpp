#pragma once
// An OMPL.app problem file (.cfg, see io/omplapp_cfg.hpp) as a Problem, set
// up the way OMPL.app's SE2/SE3RigidBodyPlanning sets it up:
//  - robot and world meshes are resolved relative to the .cfg's directory
//    (absolute names are used as they are), as ompl_benchmark and ompl_app
//    do, and read with load_mesh() (io/mesh_io.hpp);
//  - the robot is translated so that its centre is the origin of its frame:
//    the mean of all its mesh vertices, as RigidBodyGeometry::getRobotCenter
//    (scene::sceneCenter) computes it; in 2D only x and y are moved (OMPL.app
//    zeroes the centre's z, computeGeometrySpecification);
//  - the world is one fixed mesh (Geometry::add_mesh);
//  - one robot; a 2D problem is planar, state (x, y, theta), space "SE2"; a
//    3D problem is spatial, state (x, y, z, qx, qy, qz, qw), space "SE3",
//    with the rotation of theta about the normalised axis (OMPL's
//    setAxisAngle: the identity for a zero axis). theta is wrapped into
//    [-pi, pi) in 2D;
//  - the bounds of the robot's reference point are, as AppBase::setup()
//    makes them: the volume.* box when given, otherwise the axis-aligned box
//    of every world vertex (InferEnvironmentBounds with OMPL.app's default
//    factor 1 and addition 0); then, in both cases, grown to hold the start
//    and the goal positions (InferProblemDefinitionBounds). Problem::lower /
//    upper are that box (x, y in 2D; x, y, z in 3D).
// A mesh that cannot be read is an InputError "cfg:line: robot mesh: ..."
// naming the .cfg line that named it, then the mesh file and its problem.

#include <string>

#include "nncd/io/omplapp_cfg.hpp"
#include "nncd/scenario/problem.hpp"

namespace nncd {

/// Reads `cfg_path` and its meshes. Problem::name is `cfg_path`.
Problem load_omplapp_problem(const std::string& cfg_path);

/// The Problem of an already parsed `config`, mesh names resolved against
/// `base_dir` (empty: the current directory); Problem::name is config.source.
Problem make_omplapp_problem(const OmplAppConfig& config, const std::string& base_dir);

}  // namespace nncd
