#pragma once
// The world's solids as plain geometry, one entry per body: what the ray engine bakes into a
// single triangle mesh and what the naive baseline instantiates as separate Bullet objects.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sensors/ray.hpp"
#include "sim/config.hpp"
#include "sim/mesh.hpp"

namespace afrlio::sim {

enum class BodyKind { kGround, kBox, kCylinder, kMesh, kTunnel, kActor };

// Body ids are indices into Scene::bodies: the ground is 0, then boxes, cylinders, meshes,
// tunnels and actors in the order of the WorldConfig lists.
struct Body {
  BodyKind kind = BodyKind::kGround;
  int index = 0;         // position in its WorldConfig list
  std::string name;      // "world.boxes[3]"
  bool dynamic = false;  // actors only
};

struct SceneBox {
  Eigen::Isometry3d T_world_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  std::int32_t body_id = -1;
  sensors::Material material;
};

// A vertical cylinder.
struct SceneCylinder {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // centre of the bottom face
  double radius = 0.0, height = 0.0;
  std::int32_t body_id = -1;
  sensors::Material material;
};

struct SceneMesh {
  TriangleMesh mesh;  // world frame
  std::int32_t body_id = -1;
  sensors::Material material;
};

struct Scene {
  std::vector<Body> bodies;
  std::vector<SceneBox> boxes;  // the ground slab, boxes, tunnel pillars and lamps
  std::vector<SceneCylinder> cylinders;
  std::vector<SceneMesh> meshes;    // OBJ meshes and tunnel shells
  std::int32_t first_actor_id = 0;  // actors[i] has body id first_actor_id + i
};

// Thickness of the ground slab (m); its top face is z = 0.
inline constexpr double kGroundThickness = 0.1;

sensors::Material to_material(const MaterialConfig& m);

// Checks a world (see validate_world) and builds its static solids; loads the OBJ files.
// Throws std::invalid_argument naming the object, e.g. "world.tunnels[1] overlaps
// world.tunnels[0]".
Scene build_scene(const WorldConfig& config);

// Throws std::invalid_argument for values out of range: non-positive sizes, speeds or scales,
// materials outside their range, actors with fewer than two distinct waypoints, negative smoke
// extinction or fade, a smoke window that ends before it starts, and overlapping tunnels.
void validate_world(const WorldConfig& config);

}  // namespace afrlio::sim
