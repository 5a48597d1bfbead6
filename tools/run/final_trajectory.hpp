#pragma once
// The final trajectory of a run (estimate.tum): every frame's odometry pose carried by the
// correction of the smoothed keyframes around it,
//   C_k = T_world_kf_k (smoothed) * T_odom_kf_k^-1,   T_world_body = C(t) * T_odom_body,
// C(t) interpolated in time between the keyframes before and after the frame (rotation by slerp,
// translation linearly), held at the first or last keyframe's outside them. A frame at a keyframe
// gets that keyframe's smoothed pose exactly.
#include <vector>

#include "fusion/pose_graph_backend.hpp"
#include "tools/run/frame_record.hpp"

namespace afrlio::tools {

// Sets every frame's T_world_body_est from the keyframes (sorted by time). Leaves the frames
// untouched when there are no keyframes.
void apply_smoothed_keyframes(const std::vector<fusion::KeyframeEstimate>& keyframes,
                              std::vector<FrameRecord>& frames);

}  // namespace afrlio::tools
