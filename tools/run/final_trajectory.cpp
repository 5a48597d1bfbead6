#include "tools/run/final_trajectory.hpp"

#include <algorithm>

namespace afrlio::tools {
namespace {

struct Correction {
  Eigen::Quaterniond q;
  Eigen::Vector3d t;
};

Correction correction_of(const fusion::KeyframeEstimate& k) {
  const Eigen::Isometry3d C = k.T_world_body * k.T_odom_body.inverse();
  return {Eigen::Quaterniond(C.linear()).normalized(), C.translation()};
}

Eigen::Isometry3d to_isometry(const Correction& c) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = c.q.toRotationMatrix();
  T.translation() = c.t;
  return T;
}

}  // namespace

void apply_smoothed_keyframes(const std::vector<fusion::KeyframeEstimate>& keyframes,
                              std::vector<FrameRecord>& frames) {
  if (keyframes.empty()) return;
  std::vector<Correction> c;
  c.reserve(keyframes.size());
  for (const auto& k : keyframes) c.push_back(correction_of(k));
  std::size_t j = 0;  // the first keyframe after the frame
  for (FrameRecord& f : frames) {
    while (j < keyframes.size() && keyframes[j].t <= f.t) ++j;
    Correction cf;
    if (j == 0) {
      cf = c.front();
    } else if (j == keyframes.size()) {
      cf = c.back();
    } else {
      const double t0 = keyframes[j - 1].t, t1 = keyframes[j].t;
      const double a = t1 > t0 ? std::clamp((f.t - t0) / (t1 - t0), 0.0, 1.0) : 0.0;
      cf.q = c[j - 1].q.slerp(a, c[j].q).normalized();
      cf.t = (1.0 - a) * c[j - 1].t + a * c[j].t;
    }
    f.T_world_body_est = to_isometry(cf) * f.T_odom_body;
  }
}

}  // namespace afrlio::tools
