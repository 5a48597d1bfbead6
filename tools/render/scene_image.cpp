#include "tools/render/scene_image.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Eigenvalues>

#include "sim/mesh.hpp"
#include "sim/tunnel.hpp"
#include "tools/render/canvas.hpp"
#include "tools/render/map_world.hpp"
#include "tools/render/palette.hpp"
#include "tools/render/plot.hpp"

namespace afrlio::tools {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::Vector3f;

constexpr double kElevationDeg = 38.0, kAzimuthOffsetDeg = 20.0, kFovYDeg = 40.0;
constexpr double kHeadroom = 6.0;  // m above the path that must stay in view
constexpr Rgb kSky{246, 247, 250};
constexpr Rgb kGroundPlane{236, 234, 226};
constexpr Rgb kGroundGrid{212, 209, 198};

Eigen::Matrix4d look_at(const Vector3d& eye, const Vector3d& target, const Vector3d& up) {
  const Vector3d f = (target - eye).normalized();
  const Vector3d s = f.cross(up).normalized();
  const Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d perspective(double fovy_rad, double aspect, double near, double far) {
  const double f = 1.0 / std::tan(0.5 * fovy_rad);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far + near) / (near - far);
  m(2, 3) = 2.0 * far * near / (near - far);
  m(3, 2) = -1.0;
  return m;
}

Rgba lerp(Rgb a, Rgb b, double t) {
  const auto mix = [t](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(std::lround(x + (y - x) * t));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

Rgba shaded(Rgb base, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a);
  const double len = n.norm();
  const Vector3d light = Vector3d(-0.35, -0.55, 0.76).normalized();
  const double k = 0.5 + 0.5 * (len > 0.0 ? std::abs(n.dot(light)) / len : 1.0);
  return {static_cast<std::uint8_t>(std::lround(base.r * k)),
          static_cast<std::uint8_t>(std::lround(base.g * k)),
          static_cast<std::uint8_t>(std::lround(base.b * k))};
}

void add_mesh(const sim::TriangleMesh& mesh, Rgb base, std::vector<Vector3f>& corners,
              std::vector<Rgba>& colours) {
  for (const auto& t : mesh.triangles) {
    const Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    const Rgba col = shaded(base, a, b, c);
    for (const Vector3d* p : {&a, &b, &c}) {
      corners.push_back(p->cast<float>());
      colours.push_back(col);
    }
  }
}

void world_geometry(const sim::WorldConfig& w, std::vector<Vector3f>& corners,
                    std::vector<Rgba>& colours) {
  for (const auto& b : w.boxes)
    add_mesh(sim::box_mesh(sim::yaw_pose(b.center, b.yaw_deg), 0.5 * b.size), palette::kBuilding,
             corners, colours);
  for (const auto& c : w.cylinders)
    add_mesh(sim::circumscribed_prism(c.center - Vector3d(0.0, 0.0, 0.5 * c.height), c.radius,
                                      c.height, 16),
             palette::kPole, corners, colours);
  for (const auto& m : w.meshes) {
    const sim::TriangleMesh mesh = placed_mesh(m);
    add_mesh(mesh, palette::kBuilding, corners, colours);
  }
  for (const auto& t : w.tunnels) add_mesh(sim::build_tunnel(t).shell, palette::kTunnelRoof, corners, colours);
}

std::string count_text(std::size_t n) {
  char buf[32];
  if (n >= 10000) {
    std::snprintf(buf, sizeof buf, "%.1fk", n / 1000.0);
  } else {
    std::snprintf(buf, sizeof buf, "%zu", n);
  }
  return buf;
}

}  // namespace

std::optional<Vector2d> SceneCamera::project(const Vector3d& p_world) const {
  const Eigen::Vector4d clip = projection * view * p_world.homogeneous();
  if (!(clip.w() > 1e-9)) return std::nullopt;
  const double x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return Vector2d(0.5 * (x + 1.0) * size.width, 0.5 * (1.0 - y) * size.height);
}

SceneCamera scene_camera(const RunData& run, ImageSize size) {
  // What must be in view: the ground truth and the air above it (subsampled to 2000 poses).
  std::vector<Vector3d> content;
  const std::size_t n = run.groundtruth.size();
  const std::size_t stride = std::max<std::size_t>(1, n / 2000);
  for (std::size_t i = 0; i < n; i += stride) content.push_back(run.groundtruth[i].p_world_body);
  if (n > 0) content.push_back(run.groundtruth.back().p_world_body);
  if (content.empty()) content.push_back(Vector3d::Zero());
  const std::size_t base_count = content.size();
  for (std::size_t i = 0; i < base_count; ++i) content.push_back(content[i] + Vector3d(0, 0, kHeadroom));

  Eigen::AlignedBox3d box;
  for (const auto& p : content) box.extend(p);
  const Vector3d target = box.center();
  const double radius = std::max(5.0, 0.5 * box.sizes().head<2>().norm());

  // Main direction of the path (largest principal axis of its x-y positions).
  Vector2d mean = Vector2d::Zero();
  for (std::size_t i = 0; i < base_count; ++i) mean += content[i].head<2>();
  mean /= static_cast<double>(base_count);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < base_count; ++i) {
    const Vector2d d = content[i].head<2>() - mean;
    cov += d * d.transpose();
  }
  Vector2d axis(1.0, 0.0);
  if (cov.trace() > 1e-9) axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvectors().col(1);
  Vector2d side(-axis.y(), axis.x());
  if (side.y() > 0.0 || (side.y() == 0.0 && side.x() > 0.0)) side = -side;  // look from the south
  side = Eigen::Rotation2Dd(-kAzimuthOffsetDeg * M_PI / 180.0) * side;
  const double el = kElevationDeg * M_PI / 180.0;
  const Vector3d dir(side.x() * std::cos(el), side.y() * std::cos(el), std::sin(el));

  SceneCamera cam;
  cam.size = size;
  const double aspect = static_cast<double>(size.width) / size.height;
  const auto place = [&](double d) {
    cam.view = look_at(target + d * dir, target, Vector3d::UnitZ());
    const double near = std::max(0.1, 0.01 * d), far = 3.0 * d + 2.0 * radius + 250.0;
    cam.projection = perspective(kFovYDeg * M_PI / 180.0, aspect, near, far);
  };
  const auto fits = [&](double d) {
    place(d);
    for (const auto& p : content) {
      const Eigen::Vector4d c = cam.projection * cam.view * p.homogeneous();
      if (!(c.w() > 0.05 * d)) return false;
      if (std::abs(c.x() / c.w()) > 0.9 || std::abs(c.y() / c.w()) > 0.86) return false;
    }
    return true;
  };
  double lo = 0.05 * radius, hi = 60.0 * radius;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (fits(mid)) hi = mid;
    else lo = mid;
  }
  place(hi);
  return cam;
}

Image draw_scene_image(Renderer& r, const RunData& run, const RenderOptions& options) {
  const ImageSize size = options.scene;
  require_size(size, 800, 600, "scene.png");
  const SceneCamera cam = scene_camera(run, size);
  Canvas c(r.gl, r.fonts, size.width, size.height, options.supersample, kSky);
  c.begin_3d(cam.projection, cam.view);

  // The ground (slightly below z = 0 so that ground returns lie on it) and a grid.
  const Vector2d half = 0.5 * run.scenario.world.ground.size;
  {
    const float z = -0.03f;
    const float x0 = static_cast<float>(-half.x()), x1 = static_cast<float>(half.x());
    const float y0 = static_cast<float>(-half.y()), y1 = static_cast<float>(half.y());
    c.triangles_3d({{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y0, z}, {x1, y1, z}, {x0, y1, z}},
                   std::vector<Rgba>(6, kGroundPlane));
    const double step = nice_step(0.0, 2.0 * half.maxCoeff(), 20);
    std::vector<Vector3f> lines;
    for (double x = std::ceil(-half.x() / step) * step; x <= half.x(); x += step) {
      lines.emplace_back(static_cast<float>(x), y0, 0.0f);
      lines.emplace_back(static_cast<float>(x), y1, 0.0f);
    }
    for (double y = std::ceil(-half.y() / step) * step; y <= half.y(); y += step) {
      lines.emplace_back(x0, static_cast<float>(y), 0.0f);
      lines.emplace_back(x1, static_cast<float>(y), 0.0f);
    }
    c.lines_3d(lines, std::vector<Rgba>(lines.size(), kGroundGrid), 1.0);
  }

  std::array<std::size_t, 4> counts{0, 0, 0, 0};
  if (run.scene_points) {
    std::vector<Vector3f> lidar, radar;
    std::vector<Rgba> lidar_colours, radar_colours;
    for (const auto& p : *run.scene_points) {
      ++counts[static_cast<std::size_t>(p.label)];
      switch (p.label) {
        case ScenePointLabel::kLidarStatic:
          lidar.push_back(p.p_world);
          lidar_colours.push_back(lerp(palette::kLidarStaticLow, palette::kLidarStaticHigh,
                                       std::clamp(p.p_world.z() / 8.0, 0.0, 1.0)));
          break;
        case ScenePointLabel::kLidarDynamic:
          lidar.push_back(p.p_world);
          lidar_colours.push_back(palette::kLidarDynamic);
          break;
        case ScenePointLabel::kLidarSmoke:
          lidar.push_back(p.p_world);
          lidar_colours.push_back(palette::kLidarSmoke);
          break;
        case ScenePointLabel::kRadar:
          radar.push_back(p.p_world);
          radar_colours.push_back(palette::kRadar);
          break;
      }
    }
    c.points_3d(lidar, lidar_colours, 1.6);
    c.points_3d(radar, radar_colours, 4.0);
  } else {
    std::vector<Vector3f> corners;
    std::vector<Rgba> colours;
    world_geometry(run.scenario.world, corners, colours);
    c.triangles_3d(corners, colours);
  }
  c.begin_2d();

  // The trajectories over the map, broken where they pass behind the camera.
  const auto overlay = [&](const Trajectory& t, std::size_t begin, std::size_t end, double width, Rgba colour) {
    std::vector<Vector2d> line;
    for (std::size_t i = begin; i < end; ++i) {
      const auto px = cam.project(t[i].p_world_body);
      if (!px || !px->allFinite() || px->cwiseAbs().maxCoeff() > 1e5) {
        if (line.size() >= 2) c.stroke(line, width, colour);
        line.clear();
        continue;
      }
      line.push_back(*px);
    }
    if (line.size() >= 2) c.stroke(line, width, colour);
  };
  overlay(run.groundtruth, 0, run.groundtruth.size(), 6.0, palette::kGroundTruth);
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= run.estimate.size(); ++i) {
    if (i < run.estimate.size() && run.estimate_modes[i] == run.estimate_modes[begin]) continue;
    overlay(run.estimate, begin, std::min(i + 1, run.estimate.size()), 3.0,
            run.estimate_modes[begin] == OdometryMode::kRadar ? Rgba(palette::kEstimateRadar)
                                                              : Rgba(palette::kEstimateLidar));
    begin = i;
  }
  if (!run.groundtruth.empty())
    if (const auto s = cam.project(run.groundtruth.front().p_world_body)) c.ring(*s, 9.0, 2.5, palette::kGroundTruth);

  TextStyle title;
  title.size = 28.0;
  title.weight = FontWeight::kBold;
  title.colour = palette::kText;
  const RunSummary& s = run.summary;
  c.text((s.scenario.empty() ? run.scenario.name : s.scenario) + "  ·  " +
             (s.method.empty() ? std::string("unknown method") : s.method) + "  ·  " +
             (run.scene_points ? "accumulated map" : "world (no scene_points.pcd)"),
         30.0, 46.0, title);
  std::vector<LegendEntry> legend;
  if (run.scene_points) {
    legend.push_back(box_entry("LiDAR static (" + count_text(counts[0]) + ")",
                               lerp(palette::kLidarStaticLow, palette::kLidarStaticHigh, 0.4),
                               palette::kLidarStaticLow));
    legend.push_back(disc_entry("LiDAR dynamic (" + count_text(counts[1]) + ")", palette::kLidarDynamic, 5.0));
    legend.push_back(disc_entry("LiDAR smoke (" + count_text(counts[2]) + ")", palette::kLidarSmoke, 5.0));
    legend.push_back(disc_entry("radar (" + count_text(counts[3]) + ")", palette::kRadar, 5.0));
  } else {
    legend.push_back(box_entry("building", palette::kBuilding, palette::kBuildingEdge));
    legend.push_back(box_entry("tunnel", palette::kTunnelRoof, palette::kTunnelWall));
  }
  legend.push_back(line_entry("ground truth", palette::kGroundTruth, 6.0));
  legend.push_back(line_entry("estimate, LiDAR mode", palette::kEstimateLidar, 3.0));
  legend.push_back(line_entry("estimate, radar mode", palette::kEstimateRadar, 3.0));
  draw_legend(c, 30.0, 72.0, legend, 17.0);
  return c.finish();
}

}  // namespace afrlio::tools
