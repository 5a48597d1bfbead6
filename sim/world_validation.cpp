// Range checks of a WorldConfig (scene.hpp: validate_world). Every message names the object.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sim/scene.hpp"
#include "sim/tunnel.hpp"

namespace afrlio::sim {
namespace {

std::string item(const char* list, std::size_t i) {
  return std::string("world.") + list + "[" + std::to_string(i) + "]";
}

template <typename Vec>
std::string show(const Vec& v) {
  std::ostringstream os;
  os << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  os << "]";
  return os.str();
}

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

void positive(const std::string& what, double v) {
  if (!(v > 0.0) || !std::isfinite(v))
    fail(what + " must be a finite value > 0, got " + std::to_string(v));
}

template <typename Vec>
void positive_extent(const std::string& what, const Vec& v) {
  if (!((v.array() > 0.0).all() && v.allFinite()))
    fail(what + " must have every extent finite and > 0, got " + show(v));
}

template <typename Vec>
void finite(const std::string& what, const Vec& v) {
  if (!v.allFinite()) fail(what + " must be finite, got " + show(v));
}

void material(const std::string& what, const MaterialConfig& m) {
  if (!(m.reflectivity >= 0.0 && m.reflectivity <= 1.0))
    fail(what + ".reflectivity must be in [0, 1], got " + std::to_string(m.reflectivity));
  if (!(m.rcs_per_m2 >= 0.0) || !std::isfinite(m.rcs_per_m2))
    fail(what + ".rcs must be finite and >= 0, got " + std::to_string(m.rcs_per_m2));
}

void tunnels(const std::vector<TunnelConfig>& list) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& t = list[i];
    const std::string name = item("tunnels", i);
    finite(name + ".from", t.from);
    finite(name + ".to", t.to);
    if (!((t.to - t.from).norm() > 0.0)) fail(name + " has zero length (from == to)");
    positive(name + ".width", t.width);
    positive(name + ".height", t.height);
    positive(name + ".feature_spacing", t.feature_spacing);
    positive(name + ".wall_thickness", t.wall_thickness);
    material(name, t.material);
    for (std::size_t j = 0; j < i; ++j)
      if (footprints_overlap(tunnel_footprint(t), tunnel_footprint(list[j])))
        fail(name + " overlaps " + item("tunnels", j));
  }
}

void actors(const std::vector<ActorConfig>& list) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& a = list[i];
    const std::string name = item("actors", i);
    if (a.waypoints.size() < 2)
      fail(name + " needs at least 2 waypoints, got " + std::to_string(a.waypoints.size()));
    double length = 0.0;
    for (std::size_t k = 0; k < a.waypoints.size(); ++k) {
      finite(name + ".waypoints[" + std::to_string(k) + "]", a.waypoints[k]);
      if (k > 0) length += (a.waypoints[k] - a.waypoints[k - 1]).norm();
    }
    if (!(length > 0.0)) fail(name + " has a path of zero length (all waypoints coincide)");
    positive(name + ".speed", a.speed);
    positive_extent(name + ".size", a.size);
    if (!(a.start_time >= 0.0) || !std::isfinite(a.start_time))
      fail(name + ".start_time must be finite and >= 0, got " + std::to_string(a.start_time));
    material(name, a.material);
  }
}

void smoke(const std::vector<SmokeConfig>& list) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& s = list[i];
    const std::string name = item("smoke", i);
    finite(name + ".center", s.center);
    positive_extent(name + ".size", s.size);
    if (!(s.extinction >= 0.0) || !std::isfinite(s.extinction))
      fail(name + ".extinction must be finite and >= 0, got " + std::to_string(s.extinction));
    if (!(s.fade >= 0.0) || !std::isfinite(s.fade))
      fail(name + ".fade must be finite and >= 0, got " + std::to_string(s.fade));
    if ((s.start && !std::isfinite(*s.start)) || (s.end && !std::isfinite(*s.end)))
      fail(name + " has a non-finite start or end");
    if (s.start && s.end && !(*s.end > *s.start))
      fail(name + ".end (" + std::to_string(*s.end) + ") must be later than start (" +
           std::to_string(*s.start) + ")");
  }
}

}  // namespace

void validate_world(const WorldConfig& config) {
  positive_extent("world.ground.size", config.ground.size);
  material("world.ground", config.ground.material);
  for (std::size_t i = 0; i < config.boxes.size(); ++i) {
    const auto& b = config.boxes[i];
    finite(item("boxes", i) + ".center", b.center);
    positive_extent(item("boxes", i) + ".size", b.size);
    if (!std::isfinite(b.yaw_deg)) fail(item("boxes", i) + ".yaw_deg must be finite");
    material(item("boxes", i), b.material);
  }
  for (std::size_t i = 0; i < config.cylinders.size(); ++i) {
    const auto& c = config.cylinders[i];
    finite(item("cylinders", i) + ".center", c.center);
    positive(item("cylinders", i) + ".radius", c.radius);
    positive(item("cylinders", i) + ".height", c.height);
    material(item("cylinders", i), c.material);
  }
  for (std::size_t i = 0; i < config.meshes.size(); ++i) {
    const auto& m = config.meshes[i];
    finite(item("meshes", i) + ".position", m.position);
    positive(item("meshes", i) + ".scale", m.scale);
    if (!std::isfinite(m.yaw_deg)) fail(item("meshes", i) + ".yaw_deg must be finite");
    material(item("meshes", i), m.material);
  }
  tunnels(config.tunnels);
  smoke(config.smoke);
  actors(config.actors);
}

}  // namespace afrlio::sim
