#include "tools/render/map_world.hpp"

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "sim/mesh.hpp"
#include "sim/obj_loader.hpp"
#include "tools/render/palette.hpp"
#include "tools/render/render_error.hpp"

namespace afrlio::tools {
namespace {

using Eigen::Vector2d;

std::vector<Vector2d> rotated_rect(const Vector2d& centre, const Vector2d& size, double yaw_deg) {
  const Eigen::Rotation2Dd R(yaw_deg * M_PI / 180.0);
  std::vector<Vector2d> out;
  for (const auto& s : {Vector2d(-1, -1), Vector2d(1, -1), Vector2d(1, 1), Vector2d(-1, 1)})
    out.push_back(centre + R * (0.5 * size.cwiseProduct(s)));
  return out;
}

}  // namespace

void draw_world_from_above(Canvas& c, const MapView& v, const sim::WorldConfig& w) {
  TextStyle label;
  label.size = 14.0;
  label.colour = palette::kMutedText;

  for (const auto& s : w.smoke) {
    // Seen from above, a column of smoke transmits exp(-extinction * height).
    const double opacity = 0.72 * (1.0 - std::exp(-s.extinction * s.size.z()));
    const Rgba fill = Rgba(palette::kSmoke).with_alpha(static_cast<std::uint8_t>(std::lround(255.0 * opacity)));
    const Vector2d lo = v.to_pixel(s.center.head<2>() - 0.5 * s.size.head<2>());
    const Vector2d hi = v.to_pixel(s.center.head<2>() + 0.5 * s.size.head<2>());
    c.fill_rect(lo.x(), hi.y(), hi.x(), lo.y(), fill);
    if (hi.x() - lo.x() > 90.0 && lo.y() - hi.y() > 40.0) {
      std::string when;
      if (s.start || s.end)
        when = ", " + (s.start ? format_fixed(*s.start, 0) : std::string("0")) + "–" +
               (s.end ? format_fixed(*s.end, 0) : std::string("end")) + " s";
      TextStyle t = label;
      t.v = VAlign::kTop;
      t.colour = Rgba(40, 34, 60);
      c.text("smoke " + format_fixed(s.extinction, 2) + "/m" + when, lo.x() + 5.0, hi.y() + 4.0, t);
    }
  }
  for (const auto& b : w.boxes) {
    const auto px = to_pixels(v, rotated_rect(b.center.head<2>(), b.size.head<2>(), b.yaw_deg));
    c.fill_polygon(px, palette::kBuilding);
    c.stroke(px, 1.5, palette::kBuildingEdge, true);
  }
  for (const auto& m : w.meshes) {
    const sim::TriangleMesh mesh = placed_mesh(m);
    std::vector<Vector2d> corners;
    corners.reserve(mesh.triangles.size() * 3);
    for (const auto& t : mesh.triangles)
      for (const int k : t) corners.push_back(v.to_pixel(mesh.vertices[static_cast<std::size_t>(k)].head<2>()));
    c.fill_triangles(corners, palette::kBuilding);
  }
  for (const auto& cyl : w.cylinders)
    c.disc(v.to_pixel(cyl.center.head<2>()), std::max(cyl.radius * v.px_per_m, 2.5), palette::kPole);
  for (const auto& t : w.tunnels) {
    const Vector2d axis = (t.to - t.from).normalized();
    Vector2d lateral(-axis.y(), axis.x());
    const double hw = 0.5 * t.width;
    // Walls at least 2 px wide, so thin walls stay visible at any scale.
    const double th = std::max(t.wall_thickness, 2.0 / v.px_per_m);
    const auto quad = [&](double a, double b) {
      return to_pixels(v, {t.from + a * lateral, t.to + a * lateral, t.to + b * lateral,
                           t.from + b * lateral});
    };
    c.fill_polygon(quad(-hw, hw), Rgba(palette::kTunnelRoof).with_alpha(110));
    c.fill_polygon(quad(hw, hw + th), palette::kTunnelWall);
    c.fill_polygon(quad(-hw - th, -hw), palette::kTunnelWall);
    // Label on the side of the tunnel that faces the top of the image.
    if (v.to_pixel(t.from + lateral).y() > v.to_pixel(t.from).y()) lateral = -lateral;
    const Vector2d mid = v.to_pixel(0.5 * (t.from + t.to) + (hw + th) * lateral);
    TextStyle tl = label;
    tl.h = HAlign::kCenter;
    tl.v = VAlign::kBottom;
    tl.colour = palette::kTunnelWall;
    if ((t.to - t.from).norm() * v.px_per_m > 80.0)
      c.text("tunnel " + format_fixed((t.to - t.from).norm(), 0) + " m", mid.x(), mid.y() - 3.0, tl);
  }
  for (const auto& a : w.actors) {
    if (a.waypoints.empty()) continue;
    std::vector<Vector2d> pts(a.waypoints.begin(), a.waypoints.end());
    if (pts.size() >= 2) {
      const Vector2d d = pts[1] - pts[0];
      const double yaw = std::atan2(d.y(), d.x()) * 180.0 / M_PI;
      c.fill_polygon(to_pixels(v, rotated_rect(pts[0], a.size.head<2>(), yaw)),
                     Rgba(palette::kActorPath).with_alpha(170));
    }
    c.stroke(to_pixels(v, pts), 2.2, palette::kActorPath, false, Dash{10.0, 7.0});
  }
}

sim::TriangleMesh placed_mesh(const sim::MeshConfig& m) {
  sim::TriangleMesh mesh;
  try {
    mesh = sim::load_obj(m.file);
  } catch (const std::exception& e) {
    throw RenderInputError(std::string("scenario.yaml: mesh ") + e.what());
  }
  for (auto& p : mesh.vertices) p *= m.scale;
  mesh.transform(sim::yaw_pose(m.position, m.yaw_deg));
  return mesh;
}

}  // namespace afrlio::tools
