#pragma once
// Small worlds and helpers shared by the world tests.
#include <cmath>
#include <filesystem>
#include <string>

#include <Eigen/Core>

#include "sensors/ray.hpp"
#include "sim/config.hpp"

namespace afrlio::sim::testing {

inline std::filesystem::path mesh_asset(const std::string& name) {
  return std::filesystem::path(AFRLIO_SOURCE_DIR) / "assets" / "meshes" / (name + ".obj");
}

inline sensors::Ray make_ray(const Eigen::Vector3d& origin, const Eigen::Vector3d& toward,
                             double max_range = 100.0, double t = 0.0) {
  sensors::Ray r;
  r.origin = origin;
  r.direction = toward.normalized();
  r.max_range = max_range;
  r.t = t;
  return r;
}

// A bit of everything: boxes, a cylinder, a mesh, a tunnel with features, smoke and two actors.
inline WorldConfig mixed_world() {
  WorldConfig w;
  w.ground.size = {300.0, 200.0};
  for (int i = 0; i < 12; ++i) {
    BoxConfig b;
    b.center = {-60.0 + 10.0 * i, (i % 2 ? 12.0 : -12.0), 2.0 + 0.25 * i};
    b.size = {4.0 + 0.3 * i, 3.0, 4.0 + 0.5 * i};
    b.yaw_deg = 7.0 * i;
    w.boxes.push_back(b);
  }
  CylinderConfig c;
  c.center = {5.0, 4.0, 2.0};
  c.radius = 0.4;
  c.height = 4.0;
  w.cylinders.push_back(c);
  MeshConfig m;
  m.file = mesh_asset("building");
  m.position = {-20.0, 25.0, 0.0};
  m.yaw_deg = 30.0;
  w.meshes.push_back(m);
  MeshConfig car;
  car.file = mesh_asset("car");
  car.position = {12.0, -5.0, 0.0};
  w.meshes.push_back(car);
  TunnelConfig t;
  t.from = {70.0, 0.0};
  t.to = {130.0, 10.0};
  t.width = 9.0;
  t.height = 5.5;
  t.feature = TunnelFeature::kPillars;
  t.feature_spacing = 12.0;
  w.tunnels.push_back(t);
  SmokeConfig s;
  s.center = {0.0, 0.0, 3.0};
  s.size = {30.0, 20.0, 6.0};
  s.extinction = 0.2;
  s.start = 1.0;
  s.end = 50.0;
  w.smoke.push_back(s);
  ActorConfig a;
  a.waypoints = {{-10.0, 3.0}, {10.0, 3.0}, {10.0, -8.0}};
  a.speed = 1.5;
  a.loop = true;
  w.actors.push_back(a);
  ActorConfig b = a;
  b.shape = ActorShape::kCylinder;
  b.size = {0.6, 0.6, 1.7};
  b.waypoints = {{3.0, -3.0}, {3.0, 6.0}};
  b.speed = 1.1;
  b.start_time = 2.0;
  b.loop = false;
  w.actors.push_back(b);
  return w;
}

}  // namespace afrlio::sim::testing
