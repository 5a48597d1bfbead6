#pragma once
// The recent IMU samples and the filter's nominal state after each of them: what the front end
// needs to deskew a LiDAR scan (per-point time) and to move a radar frame to the LiDAR scan end
// (paper III-B). A trajectory over [t_from, t_to] is integrated afresh from the newest recorded
// state at or before t_from through the buffered samples (fusion/imu_integrator.hpp), so an
// update in the middle of a scan does not put a step into its deskew.
#include <deque>
#include <vector>

#include "fusion/imu_integrator.hpp"
#include "fusion/state.hpp"
#include "sensors/measurements.hpp"

namespace afrlio::fusion {

class ImuHistory {
 public:
  explicit ImuHistory(double keep_seconds = 1.0) : keep_(keep_seconds) {}

  // A sample (time-ordered) and the nominal state the filter reached at its stamp.
  void push(const sensors::ImuSample& sample, const NavState& state_at_sample);
  void clear();

  bool empty() const { return samples_.empty(); }
  const sensors::ImuSample& last() const { return samples_.back(); }

  // Body poses over [t_from, t_to] (t_from <= t_to). False when nothing is buffered. The
  // trajectory may extrapolate up to `max_extrapolation` past the buffered samples.
  bool trajectory(double t_from, double t_to, double max_extrapolation, PoseTrajectory& out);

 private:
  struct Entry {
    sensors::ImuSample sample;
    NavState state;
  };
  double keep_;
  std::deque<Entry> entries_;
  std::deque<sensors::ImuSample> samples_;
  std::vector<sensors::ImuSample> scratch_;
};

}  // namespace afrlio::fusion
