#include "fusion/odometry_imu_history.hpp"

#include <algorithm>

namespace afrlio::fusion {

void ImuHistory::push(const sensors::ImuSample& sample, const NavState& state_at_sample) {
  entries_.push_back(Entry{sample, state_at_sample});
  samples_.push_back(sample);
  // Keep at least two entries so that a long gap still leaves a state to start from.
  while (entries_.size() > 2 && entries_.front().sample.t < sample.t - keep_) {
    entries_.pop_front();
    samples_.pop_front();
  }
}

void ImuHistory::clear() {
  entries_.clear();
  samples_.clear();
}

bool ImuHistory::trajectory(double t_from, double t_to, double max_extrapolation, PoseTrajectory& out) {
  if (entries_.empty()) return false;
  // Newest entry at or before t_from; the oldest one if none is.
  auto it = std::upper_bound(entries_.begin(), entries_.end(), t_from,
                             [](double t, const Entry& e) { return t < e.sample.t; });
  const Entry& start = it == entries_.begin() ? entries_.front() : *std::prev(it);
  ImuState x;
  x.t = start.sample.t;
  x.R_world_body = start.state.R_world_body;
  x.p_world_body = start.state.p_world_body;
  x.v_world = start.state.v_world_body;
  x.b_g = start.state.b_gyro;
  x.b_a = start.state.b_accel;
  x.g_world = start.state.g_world;
  scratch_.assign(samples_.begin(), samples_.end());
  const double t_end = std::max(t_to, x.t);
  std::vector<ImuPose> poses;
  poses.reserve(scratch_.size() + 2);
  propagate(x, scratch_, t_end, &poses);
  // Samples at identical stamps make no interval; PoseTrajectory needs increasing times.
  std::vector<ImuPose> unique;
  unique.reserve(poses.size());
  for (const ImuPose& p : poses) {
    if (!unique.empty() && !(p.t > unique.back().t)) {
      unique.back() = p;
      continue;
    }
    unique.push_back(p);
  }
  const double before = std::max(0.0, x.t - t_from);
  out = PoseTrajectory(std::move(unique), std::max(max_extrapolation, before + 1e-6));
  return true;
}

}  // namespace afrlio::fusion
