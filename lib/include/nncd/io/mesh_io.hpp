#pragma once
// Mesh files in and out.
//
// load_mesh() reads any format assimp reads (OBJ, STL ascii and binary, PLY,
// COLLADA .dae, ...) and extracts exactly what OMPL.app extracts from it
// (omplapp/geometry/detail/assimpUtil.cpp, RigidBodyGeometry.cpp):
//  - the file is imported with OMPL.app's post-processing flags
//    (GenNormals | Triangulate | JoinIdenticalVertices | SortByPType |
//    OptimizeGraph) and assimp's default settings. One exception: COLLADA.
//    Its <up_axis> turns the scene to Y up, as assimp does and as OMPL.app's
//    problems expect (cubicles.cfg and Easy.cfg pose their robots in the
//    turned frame); its <unit meter="..."> is ignored, coordinates are used
//    as written, because the assimp those problems were made with ignored it
//    (Easy.cfg poses its inch-unit robot in inches, next to a metre-unit
//    world), while assimp 5.2 scales by it with no switch to turn it off;
//  - the node graph is walked from the root, each node's mesh placed by the
//    product of the transforms from the root down to it (a mesh instanced by
//    two nodes appears twice);
//  - `triangles` are the faces with three indices (scene::extractTriangles);
//    the line and point primitives some exporters add (SketchUp's edges) are
//    not triangles and are dropped;
//  - `vertices` are every vertex of every placed mesh, lines and points
//    included (scene::extractVertices), so vertex_average() is OMPL.app's
//    robot centre (scene::sceneCenter). These are assimp's joined vertices:
//    one per distinct (position, normal, texture coordinates, ...) in each
//    mesh, so with flat normals a corner shared by three faces counts three
//    times. This is neither the mean of the distinct positions nor the mean
//    over the triangle soup OMPL.app hands to FCL. (OMPL.app accumulates the
//    sum in float; here it is double, a difference of float rounding only.)
//
// Untrusted input: a missing or unreadable file, one assimp cannot parse, a
// face index out of range, a non-finite coordinate, or a scene without a
// single triangle is an InputError naming the path and what was wrong.
//
// write_obj() writes Wavefront OBJ, one object ("o name") per mesh, with
// every vertex at full double precision, so load_mesh() reads the triangles
// back (to assimp's float precision).

#include <ostream>
#include <string>
#include <vector>

#include "nncd/collision/mesh.hpp"

namespace nncd {

/// Reads the mesh file at `path` (see above).
TriangleMesh load_mesh(const std::string& path);

/// A mesh to export and the object name it gets.
struct NamedMesh {
  std::string name;
  const TriangleMesh* mesh = nullptr;
};

/// Writes `meshes` as one OBJ document. Names are written with whitespace and
/// control characters replaced by '_' ("object" when empty). A null mesh is
/// a programming error (std::invalid_argument).
void write_obj(std::ostream& out, const std::vector<NamedMesh>& meshes);

/// Writes `meshes` to the file `path`; InputError naming the path when the
/// file cannot be created or written.
void write_obj_file(const std::string& path, const std::vector<NamedMesh>& meshes);

}  // namespace nncd
