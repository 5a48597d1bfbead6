#pragma once
// scene.png: a 3D perspective view of the accumulated map (scene_points.pcd) with LiDAR points
// coloured by label (static shaded by height, dynamic, smoke) and radar points, and the
// trajectory (ground truth, estimate by mode) drawn over it. Without scene_points.pcd the world's
// geometry (boxes, poles, meshes, tunnels) is drawn shaded instead.
#include <optional>

#include <Eigen/Core>

#include "tools/render/image.hpp"
#include "tools/render/render_options.hpp"
#include "tools/render/run_data.hpp"

namespace afrlio::tools {

// A pinhole camera looking at the trajectory from above one side, z up.
struct SceneCamera {
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();  // OpenGL clip from camera
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();        // camera from world
  ImageSize size;
  // Image pixel of a world point; empty behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_world) const;
};

// The camera of scene.png: perpendicular to the trajectory's main direction, 38 degrees above
// the ground, as close as the whole ground truth (and 6 m above it) allows.
SceneCamera scene_camera(const RunData& run, ImageSize size);

Image draw_scene_image(Renderer& renderer, const RunData& run, const RenderOptions& options);

}  // namespace afrlio::tools
