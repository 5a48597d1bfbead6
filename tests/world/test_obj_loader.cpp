// The Wavefront OBJ reader: statement forms, index forms, triangulation and errors.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sim/obj_loader.hpp"

namespace afrlio::sim {
namespace {

TriangleMesh parse(const std::string& text) {
  std::istringstream in(text);
  return parse_obj(in, "test.obj");
}

double area(const TriangleMesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles)
    a += 0.5 *
         (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  return a;
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ObjLoader, ReadsEveryFaceCornerFormAndComments) {
  const auto m = parse(
      "# a unit square four ways\n"
      "o square\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0   # trailing comment\n"
      "vt 0 0\nvt 1 0\nvt 1 1\n"
      "vn 0 0 1\n"
      "g a\nusemtl concrete\ns off\n"
      "f 1 2 3\n"
      "f 1/1 3/3 4/2\n"
      "f 1//1 2//1 3//1\n"
      "f 1/1/1 3/2/1 4/3/1\n");
  EXPECT_EQ(m.vertices.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 4u);
  EXPECT_NEAR(area(m), 2.0, 1e-12);
  EXPECT_EQ(m.triangles[1][2], 3);
}

TEST(ObjLoader, NegativeIndicesAreRelativeToTheVerticesReadSoFar) {
  const auto m = parse("v 0 0 0\nv 2 0 0\nv 0 2 0\nf -3 -2 -1\nv 5 5 5\nf -4 -3 -1\n");
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[0], (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(m.triangles[1], (std::array<int, 3>{0, 1, 3}));
}

TEST(ObjLoader, ConcavePolygonsKeepTheirExactArea) {
  // An L-shaped hexagon of area 3 (a fan from vertex 1 would cover area outside it).
  const auto m = parse("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 3 4 5 6 1 2\n");
  ASSERT_EQ(m.triangles.size(), 4u);
  EXPECT_NEAR(area(m), 3.0, 1e-12);
  // Every triangle lies inside the L: its centroid is not in the missing square (1,2)x(1,2).
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
    EXPECT_FALSE(c.x() > 1.0 && c.y() > 1.0);
  }
}

TEST(ObjLoader, HomogeneousWeightAndLineContinuation) {
  const auto m = parse("v 2 0 0 2\nv 0 2 0 2\nv 0 0 0\nf 1 \\\n 2 3\n");
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_DOUBLE_EQ(m.vertices[0].x(), 1.0);
}

TEST(ObjLoader, ErrorsNameTheFileAndLine) {
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"),
            "test.obj:4: vertex index 7 is out of range (3 defined so far)");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"),
            "test.obj:4: degenerate face (zero area)");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nf 1 2\n"),
            "test.obj:3: a face needs at least 3 vertices, got 2");
  EXPECT_EQ(error_of("v 0 zero 0\n"), "test.obj:1: expected a finite number for y, got \"zero\"");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/4 2 3\n"),
            "test.obj:4: texture coordinate index 4 is out of range (0 defined so far)");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"),
            "test.obj:4: malformed vertex index \"0\"");
  EXPECT_EQ(error_of("# nothing\nv 0 0 0\n"), "test.obj: the mesh has no faces (1 vertices)");
}

TEST(ObjLoader, UnreadableFileIsNamed) {
  const std::string missing = "/nonexistent/dir/car.obj";
  try {
    load_obj(missing);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": cannot read the OBJ file");
  }
  EXPECT_THROW(load_obj(std::filesystem::temp_directory_path()), std::invalid_argument);
}

TEST(ObjLoader, ProjectMeshesLoad) {
  for (const char* name : {"building", "car", "pedestrian", "portal"}) {
    const auto path = std::filesystem::path(AFRLIO_SOURCE_DIR) / "assets" / "meshes" /
                      (std::string(name) + ".obj");
    const TriangleMesh m = load_obj(path);
    EXPECT_GT(m.triangles.size(), 10u) << name;
    EXPECT_GT(area(m), 1.0) << name;
    EXPECT_NEAR(m.bounds().min().z(), 0.0, 1e-9) << name << " stands on the ground";
  }
}

}  // namespace
}  // namespace afrlio::sim
