#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/stat.h>

#include "engine/scene/mesh.h"

namespace hapticd::scene {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("hapticd_mesh_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(Mesh, ObjTriangulatesPolygonsAndIgnoresExtras) {
  const TriangleMesh m = parse_obj(
      "# a unit cube: 6 quads\n"
      "o cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nvn 0 0 1\nvt 0 0\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1/1 2/1 6/1 5/1\nf 2//1 3//1 7//1 6//1\nf 3/1/1 4/1/1 8/1/1 7/1/1\nf -8 -4 -1 -5\n",
      "cube.obj");
  EXPECT_EQ(m.vertices_m.size(), 8u);
  ASSERT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.triangles[0], (std::array<int32_t, 3>{0, 3, 2}));
  EXPECT_EQ(m.triangles[1], (std::array<int32_t, 3>{0, 2, 1}));
  EXPECT_EQ(m.triangles[10], (std::array<int32_t, 3>{0, 4, 7}));  // negative indices
}

TEST(Mesh, ObjErrorsNameFileAndLine) {
  try {
    parse_obj("v 0 0 0\nv 1 0 0\nf 1 2 3\n", "bad.obj");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "bad.obj");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_THAT(e.what(), testing::HasSubstr("out of range"));
  }
  EXPECT_THROW(parse_obj("v 0 0\n", "bad.obj"), InputError);
  EXPECT_THROW(parse_obj("v 0 0 0\n", "bad.obj"), InputError);  // no faces
  EXPECT_THROW(load_obj("/nonexistent/x.obj"), InputError);
}

void put_f32(std::string& s, float v) {
  char b[4];
  std::memcpy(b, &v, 4);
  s.append(b, 4);
}

TEST(Mesh, BinaryStl) {
  std::string bytes(80, ' ');
  bytes.replace(0, 5, "solid");  // binary files that start with "solid" exist; size decides
  const uint32_t n = 2;
  bytes.append(reinterpret_cast<const char*>(&n), 4);
  for (uint32_t t = 0; t < n; ++t) {
    for (int i = 0; i < 3; ++i) put_f32(bytes, 0.0f);  // normal
    put_f32(bytes, 0.0f), put_f32(bytes, 0.0f), put_f32(bytes, static_cast<float>(t));
    put_f32(bytes, 1.0f), put_f32(bytes, 0.0f), put_f32(bytes, static_cast<float>(t));
    put_f32(bytes, 0.0f), put_f32(bytes, 1.0f), put_f32(bytes, 0.5f);
    bytes.append(2, '\0');  // attribute byte count
  }
  const std::string path = temp_path("two.stl");
  std::ofstream(path, std::ios::binary) << bytes;
  const TriangleMesh m = load_mesh(path);
  std::filesystem::remove(path);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.vertices_m.size(), 6u);
  EXPECT_TRUE(m.vertices_m[4].isApprox(Vec3(1, 0, 1)));
  EXPECT_DOUBLE_EQ(m.vertices_m[5].z(), 0.5);
}

TEST(Mesh, AsciiStl) {
  const std::string path = temp_path("tri.STL");
  std::ofstream(path) << "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 "
                         "0\n  endloop\n endfacet\n"
                         " facet normal 0 0 1\n  outer loop\n   vertex 1 0 0\n   vertex 1 1 0\n   vertex 0 1 0\n  "
                         "endloop\n endfacet\nendsolid t\n";
  const TriangleMesh m = load_mesh(path);
  std::filesystem::remove(path);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_TRUE(m.vertices_m[4].isApprox(Vec3(1, 1, 0)));
  EXPECT_THROW(parse_stl("solid x\nfacet\nouter loop\nvertex 0 0 0\nendloop\n", "short.stl"), InputError);
  EXPECT_THROW(parse_stl("garbage", "g.stl"), InputError);
}

// Issue 15 rows 2-4: a mesh path that is a device or a FIFO is refused by its type, before any read.
TEST(Mesh, DevicesAndFifosAreRefusedNotRead) {
  for (const char* target : {"/dev/zero", "/dev/urandom"}) {
    const std::string link = temp_path("device.obj");
    std::filesystem::remove(link);
    std::filesystem::create_symlink(target, link);
    try {
      load_mesh(link);
      ADD_FAILURE() << target << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, link);
      EXPECT_THAT(e.what(), testing::HasSubstr("regular file"));
    }
    std::filesystem::remove(link);
  }
  const std::string fifo = temp_path("fifo.stl");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(load_mesh(fifo), InputError);  // would block forever if it were opened for reading
  std::filesystem::remove(fifo);
}

TEST(Mesh, TriangleCapIsCheckedWhileParsing) {
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (int64_t i = 0; i <= kMaxMeshTriangles; ++i) text += "f 1 2 3\n";
  try {
    parse_obj(text, "many.obj");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3 + kMaxMeshTriangles + 1);  // the first face over the cap
    EXPECT_THAT(e.what(), testing::HasSubstr("more than 2000000 triangles"));
  }
  // One polygon counts as its fan triangles.
  std::string poly = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf";
  for (int64_t i = 0; i < kMaxMeshTriangles + 3; ++i) poly += " 1";
  EXPECT_THROW(parse_obj(poly + "\n", "polygon.obj"), InputError);
}

TEST(Mesh, BinaryStlCountIsCheckedBeforeAllocating) {
  // A header claiming more triangles than the cap, with a consistent size, is refused by its count; the
  // test fakes the size by building the string (sparse in practice: 100 MB of zeros).
  const uint32_t n = static_cast<uint32_t>(kMaxMeshTriangles) + 1;
  std::string bytes(84 + 50ull * n, '\0');
  std::memcpy(bytes.data() + 80, &n, 4);
  try {
    parse_stl(bytes, "huge.stl");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("more than 2000000 triangles"));
  }
}

// Issue 15 row 7: the finite and extent checks run on the scaled vertices.
TEST(Mesh, ScaledVerticesAreChecked) {
  const std::string path = temp_path("ten.obj");
  std::ofstream(path) << "v 0 0 0\nv 10 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_DOUBLE_EQ(load_mesh(path, 0.001).vertices_m[1].x(), 0.01);
  for (const double scale : {1e308, 1e3}) {  // overflows to inf; 10 km
    try {
      load_mesh(path, scale);
      ADD_FAILURE() << "scale " << scale << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, path);
      EXPECT_THAT(e.what(), testing::HasSubstr("vertex 2 times scale"));
      EXPECT_THAT(e.what(), testing::HasSubstr("within 1000 m"));
    }
  }
  std::filesystem::remove(path);
}

// Issue 15 row 5: one 200k-vertex polygon, fan-triangulated, puts ~10^5 triangles under every fingertip
// query (every triangle's box overlaps the others); such a mesh is refused at load, the demo's is not.
std::string polygon_obj(int vertices, double radius_m) {
  std::ostringstream s;
  for (int i = 0; i < vertices; ++i)
    s << "v " << radius_m * std::cos(2 * kPi * i / vertices) << " " << radius_m * std::sin(2 * kPi * i / vertices)
      << " 0\n";
  s << "f";
  for (int i = 1; i <= vertices; ++i) s << " " << i;
  s << "\n";
  return s.str();
}

TEST(Mesh, QueryCostRefusesLongOverlappingTriangles) {
  const std::string dir = std::getenv("HAPTICD_SOURCE_DIR") ? std::getenv("HAPTICD_SOURCE_DIR") : ".";
  const double blob = triangles_per_query(load_mesh(dir + "/scenes/meshes/blob.obj"));
  EXPECT_GT(blob, 1.0);
  EXPECT_LT(blob, 100.0);
  EXPECT_NO_THROW(check_query_cost(parse_obj(polygon_obj(500, 0.1), "small.obj"), "small.obj"));
  const std::string path = temp_path("fan.obj");
  std::ofstream(path) << polygon_obj(20000, 0.1);
  try {
    load_mesh(path, 1.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, path);
    EXPECT_THAT(e.what(), testing::HasSubstr("would test about"));
  }
  std::filesystem::remove(path);
}

TEST(Mesh, UnsupportedExtension) { EXPECT_THROW(load_mesh("x.ply"), InputError); }

TEST(Mesh, DemoBlobIsClosedAndOutward) {
  const std::string dir = std::getenv("HAPTICD_SOURCE_DIR") ? std::getenv("HAPTICD_SOURCE_DIR") : ".";
  const TriangleMesh m = load_mesh(dir + "/scenes/meshes/blob.obj");
  EXPECT_EQ(m.triangles.size(), 5120u);
  double volume_m3 = 0.0;  // positive when faces wind counter-clockwise seen from outside
  for (const auto& t : m.triangles)
    volume_m3 += m.vertices_m[t[0]].dot(m.vertices_m[t[1]].cross(m.vertices_m[t[2]])) / 6.0;
  EXPECT_NEAR(volume_m3, 4.0 / 3.0 * kPi * 0.05 * 0.05 * 0.05, 0.1e-3);
}

}  // namespace
}  // namespace hapticd::scene
