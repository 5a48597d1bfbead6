#include "sim/scene.hpp"

#include <stdexcept>

#include "sim/obj_loader.hpp"
#include "sim/tunnel.hpp"

namespace afrlio::sim {
namespace {

std::string item(const char* list, std::size_t i) {
  return std::string("world.") + list + "[" + std::to_string(i) + "]";
}

}  // namespace

sensors::Material to_material(const MaterialConfig& m) {
  return {static_cast<float>(m.reflectivity), static_cast<float>(m.rcs_per_m2), m.specular};
}

Scene build_scene(const WorldConfig& config) {
  validate_world(config);
  Scene scene;
  const auto add_body = [&](BodyKind kind, int index, std::string name, bool dynamic) {
    scene.bodies.push_back({kind, index, std::move(name), dynamic});
    return static_cast<std::int32_t>(scene.bodies.size() - 1);
  };

  const std::int32_t ground = add_body(BodyKind::kGround, 0, "world.ground", false);
  Eigen::Isometry3d T_ground = Eigen::Isometry3d::Identity();
  T_ground.translation().z() = -0.5 * kGroundThickness;
  scene.boxes.push_back({T_ground,
                         Eigen::Vector3d(0.5 * config.ground.size.x(), 0.5 * config.ground.size.y(),
                                         0.5 * kGroundThickness),
                         ground, to_material(config.ground.material)});

  for (std::size_t i = 0; i < config.boxes.size(); ++i) {
    const auto& b = config.boxes[i];
    const auto id = add_body(BodyKind::kBox, static_cast<int>(i), item("boxes", i), false);
    scene.boxes.push_back(
        {yaw_pose(b.center, b.yaw_deg), 0.5 * b.size, id, to_material(b.material)});
  }
  for (std::size_t i = 0; i < config.cylinders.size(); ++i) {
    const auto& c = config.cylinders[i];
    const auto id = add_body(BodyKind::kCylinder, static_cast<int>(i), item("cylinders", i), false);
    scene.cylinders.push_back({c.center - Eigen::Vector3d(0.0, 0.0, 0.5 * c.height), c.radius,
                               c.height, id, to_material(c.material)});
  }
  for (std::size_t i = 0; i < config.meshes.size(); ++i) {
    const auto& m = config.meshes[i];
    const auto id = add_body(BodyKind::kMesh, static_cast<int>(i), item("meshes", i), false);
    TriangleMesh mesh;
    try {
      mesh = load_obj(m.file);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(item("meshes", i) + ": " + e.what());
    }
    for (auto& v : mesh.vertices) v *= m.scale;
    mesh.transform(yaw_pose(m.position, m.yaw_deg));
    scene.meshes.push_back({std::move(mesh), id, to_material(m.material)});
  }
  for (std::size_t i = 0; i < config.tunnels.size(); ++i) {
    const auto id = add_body(BodyKind::kTunnel, static_cast<int>(i), item("tunnels", i), false);
    TunnelGeometry g = build_tunnel(config.tunnels[i]);
    scene.meshes.push_back({std::move(g.shell), id, to_material(config.tunnels[i].material)});
    // The road inside has the ground's material; where it lies on the ground, ties go to the
    // ground (the lower body id, detail/static_geometry.cpp).
    scene.meshes.push_back({std::move(g.floor), id, to_material(config.ground.material)});
    for (const auto& b : g.boxes)
      scene.boxes.push_back({b.T_world_box, b.half_extents, id, to_material(b.material)});
  }
  scene.first_actor_id = static_cast<std::int32_t>(scene.bodies.size());
  for (std::size_t i = 0; i < config.actors.size(); ++i)
    add_body(BodyKind::kActor, static_cast<int>(i), item("actors", i), true);
  return scene;
}

}  // namespace afrlio::sim
