// Mesh files: every format the data/ problems use, node transforms, OMPL.app's
// robot centre (which vertices are averaged), the COLLADA unit and up axis,
// clear errors for missing, malformed and empty meshes, and the OBJ writer
// read back through load_mesh().

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <unistd.h>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NNCD_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define NNCD_TEST_ASAN 1
#endif
#ifdef NNCD_TEST_ASAN
#include <sanitizer/lsan_interface.h>
#endif

#include "nncd/core/error.hpp"
#include "nncd/io/mesh_io.hpp"

namespace nncd {
namespace {

namespace fs = std::filesystem;

const std::string kMeshes = std::string(NNCD_DATA_DIR) + "/meshes/";

// A fresh directory per test, removed afterwards.
class MeshIo : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("nncd_test_io_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& content) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << content;
    return path.string();
  }

  fs::path dir_;
};

void expect_box(const Eigen::AlignedBox3d& box, const Vec3& lo, const Vec3& hi, double tol = 1e-6) {
  EXPECT_TRUE(box.min().isApprox(lo, tol) || (box.min() - lo).norm() < tol) << box.min().transpose();
  EXPECT_TRUE(box.max().isApprox(hi, tol) || (box.max() - hi).norm() < tol) << box.max().transpose();
}

// assimp 5.2's ASCII STL reader leaks about 2.4 KB whenever it rejects a
// file (its partial scene is never freed); that leak is assimp's, so leak
// checking is paused while such a file is read.
class IgnoreAssimpLeaks {
 public:
  IgnoreAssimpLeaks() {
#ifdef NNCD_TEST_ASAN
    __lsan_disable();
#endif
  }
  ~IgnoreAssimpLeaks() {
#ifdef NNCD_TEST_ASAN
    __lsan_enable();
#endif
  }
  IgnoreAssimpLeaks(const IgnoreAssimpLeaks&) = delete;
  IgnoreAssimpLeaks& operator=(const IgnoreAssimpLeaks&) = delete;
};

// The InputError message load_mesh(path) throws.
std::string load_error(const std::string& path) {
  try {
    load_mesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << ": no InputError";
  return "";
}

// ---------------------------------------------------------------------------
// Formats

TEST_F(MeshIo, ObjQuadsAreTriangulated) {
  const TriangleMesh m = load_mesh(kMeshes + "box_robot.obj");
  EXPECT_EQ(m.triangle_count(), 12u);
  expect_box(m.bounding_box(), Vec3(2, 3, 4), Vec3(3, 4, 5));
  // Flat normals: each corner once per face that meets there.
  EXPECT_EQ(m.vertices.size(), 24u);
  EXPECT_TRUE(m.vertex_average().isApprox(Vec3(2.5, 3.5, 4.5), 1e-9));
}

TEST_F(MeshIo, AsciiStl) {
  const TriangleMesh m = load_mesh(kMeshes + "l_robot.stl");
  EXPECT_EQ(m.triangle_count(), 20u);
  expect_box(m.bounding_box(), Vec3(0, 0, 0), Vec3(3, 2, 1));
}

TEST_F(MeshIo, BinaryStl) {
  // A tetrahedron: 80-byte header, count, then normal, 3 vertices, attribute per facet.
  const float v[4][3] = {{0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0, 4}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string bytes(80, ' ');
  bytes.replace(0, 15, "nncd binary stl");  // not "solid": binary
  const std::uint32_t count = 4;
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& f : faces) {
    const float normal[3] = {0, 0, 0};
    bytes.append(reinterpret_cast<const char*>(normal), 12);
    for (int k : f) bytes.append(reinterpret_cast<const char*>(v[k]), 12);
    bytes.append(2, '\0');
  }
  ASSERT_EQ(bytes.size(), 84u + 4u * 50u);
  const TriangleMesh m = load_mesh(write("tetra.stl", bytes));
  EXPECT_EQ(m.triangle_count(), 4u);
  expect_box(m.bounding_box(), Vec3(0, 0, 0), Vec3(2, 3, 4));
}

TEST_F(MeshIo, AsciiPlyQuads) {
  const TriangleMesh m = load_mesh(kMeshes + "wall_hole.ply");
  EXPECT_EQ(m.triangle_count(), 48u);
  expect_box(m.bounding_box(), Vec3(-0.25, -5, -5), Vec3(0.25, 5, 5));
  // No triangle crosses the hole |y|, |z| < 1.5 at x = 0.
  for (const auto& t : m.triangles) {
    Vec3 c = Vec3::Zero();
    for (auto i : t) c += m.vertices[i] / 3.0;
    EXPECT_FALSE(std::abs(c.y()) < 1.5 - 1e-9 && std::abs(c.z()) < 1.5 - 1e-9) << c.transpose();
  }
}

TEST_F(MeshIo, ColladaNodeTransformsAreApplied) {
  // One unit cube, instanced by a <matrix> node and by a <scale> node under a <translate> node.
  const TriangleMesh m = load_mesh(kMeshes + "slot_world.dae");
  EXPECT_EQ(m.triangle_count(), 24u);
  // The file's <unit meter="0.01"> is ignored: coordinates as written.
  expect_box(m.bounding_box(), Vec3(-0.25, -5, -2), Vec3(0.25, 5, 2));
  int minus = 0, plus = 0;
  for (const auto& t : m.triangles) {
    Eigen::AlignedBox3d box;
    for (auto i : t) box.extend(m.vertices[i]);
    if (box.max().y() <= -0.6 + 1e-6 && box.min().y() >= -5 - 1e-6) ++minus;
    if (box.min().y() >= 0.6 - 1e-6 && box.max().y() <= 5 + 1e-6) ++plus;
  }
  EXPECT_EQ(minus, 12);
  EXPECT_EQ(plus, 12);
}

constexpr const char* kTriangleDae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>%UNIT%<up_axis>%UP%</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="15">0 0 0 1 0 0 0 0 1 10 10 10 11 10 10</float_array>
      <technique_common><accessor source="#pa" count="5" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
    %LINES%
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n">
    <matrix>1 0 0 5 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url="#g"/>
  </node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";

std::string triangle_dae(const std::string& up, const std::string& unit, bool lines) {
  std::string s = kTriangleDae;
  auto put = [&](const std::string& key, const std::string& value) { s.replace(s.find(key), key.size(), value); };
  put("%UP%", up);
  put("%UNIT%", unit);
  put("%LINES%",
      lines ? R"(<lines count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>3 4</p></lines>)" : "");
  return s;
}

TEST_F(MeshIo, ColladaZUpIsTurnedToYUpAndTheUnitIsIgnored) {
  // assimp (and so OMPL.app) turns Z_UP scenes so that y is up: (x, y, z) -> (x, z, -y).
  const TriangleMesh z_up =
      load_mesh(write("z.dae", triangle_dae("Z_UP", R"(<unit meter="0.0254" name="inch"/>)", false)));
  ASSERT_EQ(z_up.triangle_count(), 1u);
  expect_box(z_up.bounding_box(), Vec3(5, 0, 0), Vec3(6, 1, 0));
  const TriangleMesh y_up = load_mesh(write("y.dae", triangle_dae("Y_UP", R"(<unit meter = '2'/>)", false)));
  expect_box(y_up.bounding_box(), Vec3(5, 0, 0), Vec3(6, 0, 1));
}

TEST_F(MeshIo, ColladaBadUnitIsAnError) {
  const std::string path = write("u.dae", triangle_dae("Y_UP", R"(<unit meter="0"/>)", false));
  const std::string what = load_error(path);
  EXPECT_NE(what.find(path), std::string::npos) << what;
  EXPECT_NE(what.find("unit"), std::string::npos) << what;
}

// ---------------------------------------------------------------------------
// OMPL.app's centre: the mean of assimp's joined vertices, lines included.

TEST_F(MeshIo, CentreIsTheMeanOfJoinedVerticesNotOfPositionsNorOfTheSoup) {
  // A square pyramid, apex (0, 0, 1): the apex meets 4 faces, each base corner 3.
  const TriangleMesh m = load_mesh(write("pyramid.obj",
                                         "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nv 0 0 1\n"
                                         "f 1 4 3 2\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n"));
  EXPECT_EQ(m.triangle_count(), 6u);
  ASSERT_EQ(m.vertices.size(), 16u);  // 4 (apex) + 4 x 3 (base corners)
  EXPECT_NEAR(m.vertex_average().z(), 4.0 / 16.0, 1e-12);
  // What it is not: the mean of the 5 distinct positions (0.2), nor of the 18 soup vertices (2/9).
  std::set<std::array<double, 3>> distinct;
  double soup = 0.0;
  for (const auto& t : m.triangles)
    for (auto i : t) {
      distinct.insert({m.vertices[i].x(), m.vertices[i].y(), m.vertices[i].z()});
      soup += m.vertices[i].z() / 18.0;
    }
  EXPECT_EQ(distinct.size(), 5u);
  EXPECT_NEAR(soup, 2.0 / 9.0, 1e-12);
}

TEST_F(MeshIo, LRobotCentre) {
  // Every corner of the L prism meets 3 faces, so the centre is the mean of
  // its 12 corners, (4/3, 1, 1/2), not its centroid (5/4, 3/4, 1/2).
  const TriangleMesh m = load_mesh(kMeshes + "l_robot.stl");
  EXPECT_EQ(m.vertices.size(), 36u);
  EXPECT_TRUE(m.vertex_average().isApprox(Vec3(4.0 / 3.0, 1.0, 0.5), 1e-7)) << m.vertex_average().transpose();
}

TEST_F(MeshIo, LinePrimitivesAreNotTrianglesButCountInTheCentre) {
  const TriangleMesh m = load_mesh(write("lines.dae", triangle_dae("Y_UP", "", true)));
  EXPECT_EQ(m.triangle_count(), 1u);
  expect_box(m.bounding_box(), Vec3(5, 0, 0), Vec3(6, 0, 1));  // triangles only
  ASSERT_EQ(m.vertices.size(), 5u);
  // (5 + 6 + 5 + 15 + 16) / 5, (0 + 0 + 0 + 10 + 10) / 5, (0 + 0 + 1 + 10 + 10) / 5
  EXPECT_TRUE(m.vertex_average().isApprox(Vec3(47.0 / 5, 4.0, 21.0 / 5), 1e-6)) << m.vertex_average().transpose();
}

// ---------------------------------------------------------------------------
// Errors name the file and what was wrong.

TEST_F(MeshIo, MissingFileOrDirectory) {
  const std::string missing = (dir_ / "nope.obj").string();
  std::string what = load_error(missing);
  EXPECT_EQ(what.rfind(missing + ":", 0), 0u) << what;
  EXPECT_NE(what.find("no such file"), std::string::npos) << what;
  what = load_error(dir_.string());
  EXPECT_NE(what.find("directory"), std::string::npos) << what;
}

TEST_F(MeshIo, MalformedFiles) {
  std::string garbage(300, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<char>((i * 7919 + 13) % 251);
  const std::pair<const char*, std::string> cases[] = {
      {"empty.obj", ""},
      {"garbage.ply", garbage},
      {"garbage.stl", garbage},
      {"truncated.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0"},
      {"truncated.dae", "<?xml version=\"1.0\"?><COLLADA><libr"},
      {"bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n"},
      {"unknown.xyz", "hello"},
  };
  for (const auto& [name, content] : cases) {
    const std::string path = write(name, content);
    const IgnoreAssimpLeaks ignore;
    const std::string what = load_error(path);
    EXPECT_EQ(what.rfind(path + ":", 0), 0u) << name << ": " << what;
  }
}

TEST_F(MeshIo, NoTriangles) {
  for (const auto& [name, content] : {std::pair<const char*, const char*>{"points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"},
                                      {"lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n"}}) {
    const std::string path = write(name, content);
    const std::string what = load_error(path);
    EXPECT_EQ(what.rfind(path + ":", 0), 0u) << what;
    EXPECT_NE(what.find("no triangles"), std::string::npos) << what;
  }
}

TEST_F(MeshIo, NonFiniteCoordinates) {
  for (const auto& [name, content] :
       {std::pair<const char*, const char*>{"nan.stl",
                                            "solid x\nfacet normal 0 0 1\nouter loop\nvertex nan 0 0\nvertex 1 0 0\n"
                                            "vertex 0 1 0\nendloop\nendfacet\nendsolid x\n"},
        {"overflow.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n"}}) {
    const std::string path = write(name, content);
    const std::string what = load_error(path);
    EXPECT_EQ(what.rfind(path + ":", 0), 0u) << what;
    EXPECT_NE(what.find("non-finite"), std::string::npos) << what;
  }
}

// ---------------------------------------------------------------------------
// OBJ export

std::multiset<std::array<long long, 3>> triangle_keys(const TriangleMesh& m) {
  // Each triangle as its centroid on a 1e-5 grid: order- and winding-free.
  std::multiset<std::array<long long, 3>> keys;
  for (const auto& t : m.triangles) {
    const Vec3 c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
    keys.insert({std::llround(c.x() * 1e5), std::llround(c.y() * 1e5), std::llround(c.z() * 1e5)});
  }
  return keys;
}

TEST_F(MeshIo, ObjRoundTrip) {
  const TriangleMesh box = box_mesh(Vec3(-1, -2, -3), Vec3(0.5, 0.25, 0.125));
  const TriangleMesh prism = prism_mesh({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}, -0.5, 0.7);
  const std::string path = (dir_ / "out.obj").string();
  write_obj_file(path, {{"world", &box}, {"robot 0\n", &prism}});

  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\no world\n"), std::string::npos);
  EXPECT_NE(text.find("\no robot_0_\n"), std::string::npos);  // whitespace made '_'

  const TriangleMesh back = load_mesh(path);
  EXPECT_EQ(back.triangle_count(), box.triangle_count() + prism.triangle_count());
  TriangleMesh both = box;
  both.append(prism);
  expect_box(back.bounding_box(), both.bounding_box().min(), both.bounding_box().max(), 1e-6);
  EXPECT_EQ(triangle_keys(back), triangle_keys(both));
}

TEST_F(MeshIo, ObjWriterIndicesAreGlobalAndOneBased) {
  const TriangleMesh a = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  std::ostringstream out;
  write_obj(out, {{"a", &a}, {"", &a}});
  const std::string text = out.str();
  EXPECT_NE(text.find("o object\n"), std::string::npos);
  EXPECT_NE(text.find("f 9 11 10\n"), std::string::npos) << text;  // the second box's first face: 1 3 2 + 8
  EXPECT_EQ(text.find("f 0 "), std::string::npos);
}

TEST_F(MeshIo, ObjWriterErrors) {
  std::ostringstream out;
  EXPECT_THROW(write_obj(out, {{"null", nullptr}}), std::invalid_argument);
  const TriangleMesh a = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const std::string path = (dir_ / "no_such_dir" / "x.obj").string();
  try {
    write_obj_file(path, {{"a", &a}});
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace nncd
