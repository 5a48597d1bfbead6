// Building a scene from a WorldConfig: body ids, baked geometry and the errors for bad input.
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sim/scene.hpp"
#include "sim/world.hpp"
#include "world_fixtures.hpp"

namespace afrlio::sim {
namespace {

std::string error_of(const WorldConfig& w) {
  try {
    World world(w);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, BodiesAreNumberedInConfigOrder) {
  const WorldConfig w = testing::mixed_world();
  const Scene s = build_scene(w);
  ASSERT_EQ(s.bodies.size(), 1 + w.boxes.size() + 1 + 2 + 1 + 2);
  EXPECT_EQ(s.bodies[0].kind, BodyKind::kGround);
  EXPECT_EQ(s.bodies[1].name, "world.boxes[0]");
  EXPECT_EQ(s.bodies[13].name, "world.cylinders[0]");
  EXPECT_EQ(s.bodies[14].name, "world.meshes[0]");
  EXPECT_EQ(s.bodies[16].name, "world.tunnels[0]");
  EXPECT_EQ(s.first_actor_id, 17);
  EXPECT_TRUE(s.bodies[18].dynamic);
  EXPECT_FALSE(s.bodies[16].dynamic);
}

TEST(Scene, StaticMeshCarriesABodyPerTriangle) {
  const World world(testing::mixed_world(), WorldOptions{1});
  const auto& mesh = world.static_mesh();
  const auto bodies = world.static_triangle_bodies();
  ASSERT_EQ(bodies.size(), mesh.triangles.size());
  std::vector<int> count(world.bodies().size(), 0);
  for (const auto b : bodies) ++count.at(b);
  for (std::size_t id = 0; id < 17; ++id) EXPECT_GT(count[id], 0) << world.bodies()[id].name;
  EXPECT_EQ(count[17], 0);  // actors are not static
  const auto box = world.bounds();
  EXPECT_NEAR(box.min().x(), -150.0, 1e-9);
  EXPECT_NEAR(box.max().y(), 100.0, 1e-9);
}

TEST(Scene, BadInputNamesTheObject) {
  auto w = testing::mixed_world();
  TunnelConfig t2 = w.tunnels[0];
  t2.from = {100.0, -20.0};
  t2.to = {100.0, 20.0};
  w.tunnels.push_back(t2);
  EXPECT_EQ(error_of(w), "world.tunnels[1] overlaps world.tunnels[0]");

  w = testing::mixed_world();
  w.actors[1].waypoints.resize(1);
  EXPECT_EQ(error_of(w), "world.actors[1] needs at least 2 waypoints, got 1");
  w = testing::mixed_world();
  w.actors[0].speed = 0.0;
  EXPECT_EQ(error_of(w), "world.actors[0].speed must be a finite value > 0, got 0.000000");
  w = testing::mixed_world();
  w.actors[0].waypoints = {{1.0, 1.0}, {1.0, 1.0}};
  EXPECT_EQ(error_of(w), "world.actors[0] has a path of zero length (all waypoints coincide)");
  w = testing::mixed_world();
  w.smoke[0].extinction = -0.1;
  EXPECT_EQ(error_of(w), "world.smoke[0].extinction must be finite and >= 0, got -0.100000");
  w = testing::mixed_world();
  w.boxes[3].size.y() = 0.0;
  EXPECT_EQ(error_of(w),
            "world.boxes[3].size must have every extent finite and > 0, got [4.9, 0, 5.5]");
  w = testing::mixed_world();
  w.cylinders[0].material.reflectivity = 1.5;
  EXPECT_EQ(error_of(w), "world.cylinders[0].reflectivity must be in [0, 1], got 1.500000");
  w = testing::mixed_world();
  w.tunnels[0].to = w.tunnels[0].from;
  EXPECT_EQ(error_of(w), "world.tunnels[0] has zero length (from == to)");
}

TEST(Scene, MeshErrorsNameTheMeshAndTheFile) {
  auto w = testing::mixed_world();
  w.meshes[1].file = "/nonexistent/car.obj";
  EXPECT_EQ(error_of(w), "world.meshes[1]: /nonexistent/car.obj: cannot read the OBJ file");

  const auto path = std::filesystem::temp_directory_path() / "afrlio_flat.obj";
  {
    std::ofstream out(path);
    out << "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n";
  }
  w.meshes[1].file = path;
  EXPECT_EQ(error_of(w), "world.meshes[1]: " + path.string() + ":4: degenerate face (zero area)");
  {
    std::ofstream out(path);
    out << "# empty\n";
  }
  EXPECT_EQ(error_of(w),
            "world.meshes[1]: " + path.string() + ": the mesh has no faces (0 vertices)");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace afrlio::sim
