#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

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
