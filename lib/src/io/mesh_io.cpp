#include "nncd/io/mesh_io.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <utility>

#include "nncd/core/error.hpp"

namespace nncd {
namespace {

// OMPL.app's flags (RigidBodyGeometry::addRobotMesh / addEnvironmentMesh):
// the same flags give the same vertices, hence the same robot centre.
constexpr unsigned kOmplAppFlags = aiProcess_GenNormals | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                   aiProcess_SortByPType | aiProcess_OptimizeGraph;

Eigen::Affine3d to_affine(const aiMatrix4x4& m) {
  // assimp applies only the top 3x4 block to a point (no projective divide).
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  a.matrix().row(0) << m.a1, m.a2, m.a3, m.a4;
  a.matrix().row(1) << m.b1, m.b2, m.b3, m.b4;
  a.matrix().row(2) << m.c1, m.c2, m.c3, m.c4;
  return a;
}

std::string mesh_label(const aiMesh& mesh, unsigned index) {
  std::string label = "mesh " + std::to_string(index);
  if (mesh.mName.length > 0) label += " ('" + std::string(mesh.mName.C_Str()) + "')";
  return label;
}

void check_readable(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(path + ": cannot open the mesh file: no such file");
  if (std::filesystem::is_directory(status))
    throw InputError(path + ": cannot open the mesh file: it is a directory, expected a mesh file");
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw InputError(path + ": cannot open the mesh file: permission denied or unreadable");
}

TriangleMesh extract(const aiScene& scene, const std::string& path) {
  TriangleMesh out;
  if (scene.mRootNode == nullptr) return out;
  // Depth-first from the root, each node with the product of the transforms
  // above it, as scene::extractTrianglesAux does (without the recursion, so
  // a deep graph cannot overflow the stack).
  std::vector<std::pair<const aiNode*, Eigen::Affine3d>> stack;
  stack.emplace_back(scene.mRootNode, to_affine(scene.mRootNode->mTransformation));
  while (!stack.empty()) {
    const auto [node, transform] = stack.back();
    stack.pop_back();
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const unsigned index = node->mMeshes[i];
      if (index >= scene.mNumMeshes || scene.mMeshes[index] == nullptr)
        throw InputError(path + ": malformed mesh file: a node names mesh " + std::to_string(index) + " of " +
                         std::to_string(scene.mNumMeshes));
      const aiMesh& mesh = *scene.mMeshes[index];
      const std::size_t base = out.vertices.size();
      if (base + mesh.mNumVertices > std::numeric_limits<std::uint32_t>::max())
        throw InputError(path + ": the mesh has more than 2^32 - 1 vertices");
      for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        const aiVector3D& p = mesh.mVertices[v];
        const Vec3 placed = transform * Vec3(p.x, p.y, p.z);
        if (!placed.allFinite())
          throw InputError(path + ": vertex " + std::to_string(v) + " of " + mesh_label(mesh, index) +
                           " has a non-finite coordinate, expected finite numbers");
        out.vertices.push_back(placed);
      }
      for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) continue;  // lines and points (SortByPType split them off)
        std::array<std::uint32_t, 3> triangle{};
        for (int k = 0; k < 3; ++k) {
          if (face.mIndices[k] >= mesh.mNumVertices)
            throw InputError(path + ": malformed mesh file: face " + std::to_string(f) + " of " +
                             mesh_label(mesh, index) + " uses vertex " + std::to_string(face.mIndices[k]) + " of " +
                             std::to_string(mesh.mNumVertices));
          triangle[k] = static_cast<std::uint32_t>(base + face.mIndices[k]);
        }
        out.triangles.push_back(triangle);
      }
    }
    for (unsigned c = node->mNumChildren; c-- > 0;)  // reversed, so children pop in order
      if (node->mChildren[c] != nullptr)
        stack.emplace_back(node->mChildren[c], transform * to_affine(node->mChildren[c]->mTransformation));
  }
  return out;
}

bool is_collada(const aiScene& scene) {
  aiString format;
  return scene.mMetaData != nullptr && scene.mMetaData->Get("SourceAsset_Format", format) &&
         std::string_view(format.C_Str()).starts_with("Collada");
}

// The meter="..." of the <unit> in the document's first <asset> (the root's),
// 1 when absent, as assimp's ColladaParser reads it.
double collada_unit(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t asset = text.find("<asset");
  if (asset == std::string::npos) return 1.0;
  const std::size_t asset_end = text.find("</asset", asset);
  const std::size_t unit = text.find("<unit", asset);
  if (unit == std::string::npos || unit > asset_end) return 1.0;
  const std::string_view tag(text.data() + unit, std::min(text.find('>', unit), text.size()) - unit);
  std::size_t at = tag.find("meter");
  if (at == std::string_view::npos) return 1.0;
  at = tag.find_first_not_of(" \t\r\n", at + 5);
  if (at == std::string_view::npos || tag[at] != '=') return 1.0;
  at = tag.find_first_not_of(" \t\r\n", at + 1);
  if (at == std::string_view::npos || (tag[at] != '"' && tag[at] != '\'')) return 1.0;
  const std::size_t close = tag.find(tag[at], at + 1);
  if (close == std::string_view::npos) return 1.0;
  const std::string_view number = tag.substr(at + 1, close - at - 1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
  if (ec != std::errc() || end != number.data() + number.size() || !std::isfinite(value) || !(value > 0.0))
    throw InputError(path + ": the COLLADA <unit meter=\"" + std::string(number) +
                     "\"> is not a positive number, expected e.g. meter=\"0.0254\"");
  return value;
}

std::string object_name(const std::string& name) {
  std::string out;
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    out += (u <= ' ' || u == 0x7f) ? '_' : c;
  }
  return out.empty() ? "object" : out;
}

}  // namespace

TriangleMesh load_mesh(const std::string& path) {
  check_readable(path);
  Assimp::Importer importer;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(path, kOmplAppFlags);
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read the mesh file: " + e.what());
  }
  if (scene == nullptr) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown format or malformed file";
    throw InputError(path + ": cannot read the mesh file: " + why);
  }
  TriangleMesh mesh = extract(*scene, path);
  if (is_collada(*scene)) {
    // OMPL.app's problems were written for COLLADA read without its <unit>
    // (Easy_robot.dae is in inches, Easy_env.dae in metres, and Easy.cfg
    // poses the robot in inches); assimp 5.2 scales the root node by it, with
    // no switch to turn that off, so the uniform scale is undone here.
    const double unit = collada_unit(path);
    if (unit != 1.0)
      for (Vec3& v : mesh.vertices) v /= unit;
  }
  if (mesh.empty())
    throw InputError(path + ": the mesh file has no triangles" +
                     (scene->mNumMeshes == 0
                          ? std::string(" (no meshes)")
                          : " (" + std::to_string(scene->mNumMeshes) + " meshes, none with a triangle)") +
                     ", expected a surface made of triangles or polygons");
  return mesh;
}

void write_obj(std::ostream& out, const std::vector<NamedMesh>& meshes) {
  std::size_t triangle_total = 0;
  for (const NamedMesh& m : meshes) {
    if (m.mesh == nullptr) throw std::invalid_argument("write_obj: null mesh for object '" + m.name + "'");
    triangle_total += m.mesh->triangle_count();
  }
  const auto old_precision = out.precision(std::numeric_limits<double>::max_digits10);
  out << "# nncd: " << meshes.size() << " objects, " << triangle_total << " triangles\n";
  std::size_t base = 1;  // OBJ indices are 1-based and global to the file
  for (const NamedMesh& m : meshes) {
    out << "o " << object_name(m.name) << '\n';
    for (const Vec3& v : m.mesh->vertices) out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& t : m.mesh->triangles)
      out << "f " << base + t[0] << ' ' << base + t[1] << ' ' << base + t[2] << '\n';
    base += m.mesh->vertices.size();
  }
  out.precision(old_precision);
}

void write_obj_file(const std::string& path, const std::vector<NamedMesh>& meshes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path + ": cannot create the file for writing");
  write_obj(out, meshes);
  out.flush();
  if (!out) throw InputError(path + ": write failed (disk full or I/O error)");
}

}  // namespace nncd
