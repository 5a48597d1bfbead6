// The odometry front end: IMU handling, static initialisation, propagation and the output.
// LiDAR scans: odometry_lidar.cpp; radar frames: odometry_radar.cpp; shared state: odometry_impl.hpp.
#include "fusion/odometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "fusion/initialization.hpp"
#include "fusion/odometry_impl.hpp"

namespace afrlio::fusion {
namespace {

bool finite_sample(const sensors::ImuSample& s) {
  return std::isfinite(s.t) && s.gyro.allFinite() && s.accel.allFinite();
}

void validate(const OdometryConfig& c) {
  const auto& in = c.lidar_input;
  if (!(in.min_range >= 0.0) || !(in.max_range > in.min_range) || !(in.scan_leaf_size > 0.0) ||
      !(in.time_slack >= 0.0) || !(in.max_radar_age >= 0.0)) {
    throw std::invalid_argument(
        "Odometry: lidar_input needs 0 <= min_range < max_range, scan_leaf_size > 0 and "
        "non-negative time_slack and max_radar_age.");
  }
  if (c.degeneracy_neighbours < 3 || c.degeneracy_neighbours > Neighbours::kMax) {
    throw std::invalid_argument("Odometry: degeneracy_neighbours must be 3.." + std::to_string(Neighbours::kMax) +
                                ", got " + std::to_string(c.degeneracy_neighbours) + ".");
  }
  if (c.degeneracy_stride < 1) {
    throw std::invalid_argument("Odometry: degeneracy_stride must be at least 1, got " +
                                std::to_string(c.degeneracy_stride) + ".");
  }
  if (c.doppler_readmit_after < 0 || !(c.doppler_readmit_max_sigma > 0.0) ||
      !(c.doppler_readmit_max_inflation >= 1.0)) {
    throw std::invalid_argument(
        "Odometry: doppler_readmit_after must be >= 0, doppler_readmit_max_sigma positive and "
        "doppler_readmit_max_inflation at least 1.");
  }
  if (!(c.lidar_subspace_min_eigenvalue >= 0.0) || !(c.lidar_subspace_max_age >= 0.0)) {
    throw std::invalid_argument("Odometry: lidar_subspace_min_eigenvalue and lidar_subspace_max_age must be >= 0.");
  }
  if (!(c.doppler_chi2_gate > 0.0) || !(c.imu_gap_periods > 1.0) || !(c.max_stamp_lag >= 0.0)) {
    throw std::invalid_argument(
        "Odometry: doppler_chi2_gate must be positive, imu_gap_periods above 1 and max_stamp_lag >= 0.");
  }
}

}  // namespace

Odometry::Impl::Impl(const OdometryConfig& c, const Extrinsics& e)
    : config((validate(c), c)),
      extrinsics(e),
      lidar_map([&c] {
        VoxelMapConfig m = c.lidar_map;
        m.keep_first = m.keep_first || c.lidar_input.map_first_wins;
        return m;
      }()),
      radar_map(c.radar_map),
      scan_map(VoxelMapConfig{c.lidar_input.scan_leaf_size, 4, 1e6, 1e6, false}),
      lidar_model(lidar_map, c.point_to_plane, c.lidar_min_planarity, c.degeneracy_min_planarity,
                  c.lidar_plane_uncertainty),
      radar_model(radar_map, c.radar_match),
      doppler(e.T_body_radar, c.doppler),
      radar_preprocessor(c.radar, e.T_body_radar),
      downsampler(c.lidar_input.scan_leaf_size, c.degeneracy_from_scan && c.degeneracy_leaf_fit),
      point_downsampler(c.lidar_input.scan_leaf_size),
      detector(c.degradation),
      last_lidar_t(-std::numeric_limits<double>::infinity()),
      last_radar_t(-std::numeric_limits<double>::infinity()) {
  if (!e.T_body_lidar.matrix().allFinite() || !e.T_body_radar.matrix().allFinite()) {
    throw std::invalid_argument("Odometry: an extrinsic (T_body_lidar or T_body_radar) is not finite.");
  }
  mode = c.method == Method::kRio ? Mode::kRadar : Mode::kLidar;
}

bool Odometry::Impl::try_initialize() {
  const StaticInitResult init = initialize_static(init_buffer, config.init);
  if (!init.ok) {
    // Keep a little more than one window of samples.
    const double t_keep = init_buffer.back().t - 1.5 * config.init.window;
    const auto first = std::find_if(init_buffer.begin(), init_buffer.end(),
                                    [t_keep](const sensors::ImuSample& s) { return s.t >= t_keep; });
    init_buffer.erase(init_buffer.begin(), first);
    return false;
  }
  // Nominal sample period from the window (the gap test needs it).
  const std::size_t n = init_buffer.size();
  if (n >= 2) imu_period = (init_buffer.back().t - init_buffer.front().t) / double(n - 1);
  filter.emplace(init.state, init.covariance, config.imu_noise, config.update);
  t_filter = init_buffer.back().t;
  last_good_state = init.state;
  last_good_covariance = init.covariance;
  history.clear();
  history.push(init_buffer.back(), init.state);
  init_buffer.clear();
  init_buffer.shrink_to_fit();
  return true;
}

void Odometry::Impl::add_imu(const sensors::ImuSample& s) {
  if (!finite_sample(s) || (have_imu && !(s.t > last_imu.t))) {
    ++counters.imu_rejected;
    return;
  }
  const double dt_since_last = have_imu ? s.t - last_imu.t : 0.0;
  have_imu = true;
  last_imu = s;
  if (!filter) {
    init_buffer.push_back(s);
    const double span = init_buffer.back().t - init_buffer.front().t;
    if (span >= config.init.window * (1.0 - 1e-9)) try_initialize();
    return;
  }
  if (dt_since_last > config.imu_gap_periods * imu_period) ++counters.imu_gaps;
  // Sample k is the average over (t_{k-1}, t_k]; the filter may already be past t_{k-1}
  // (propagated to a LiDAR or radar stamp with the previous sample).
  if (s.t > t_filter) {
    try {
      filter->predict(s.gyro, s.accel, s.t - t_filter);
      t_filter = s.t;
    } catch (const std::invalid_argument&) {
      ++counters.imu_rejected;
      return;
    }
    guard_filter();
  }
  history.push(s, filter->state());
}

void Odometry::Impl::propagate_to(double t) {
  if (!filter || !(t > t_filter)) return;
  filter->predict(last_imu.gyro, last_imu.accel, t - t_filter);
  t_filter = t;
  guard_filter();
}

void Odometry::Impl::guard_filter() {
  if (!filter) return;
  const NavState& x = filter->state();
  const StateMatrix& P = filter->covariance();
  if (x.is_finite() && P.allFinite() && P.diagonal().minCoeff() > 0.0) {
    last_good_state = x;
    last_good_covariance = P;
    return;
  }
  // Never emit NaN: go back to the last finite state with an inflated covariance.
  ++counters.filter_resets;
  filter->reset(last_good_state, last_good_covariance + StateMatrix::Identity() * 1e-4);
}

bool Odometry::Impl::accept_stamp(double t, double& last_t) const {
  if (!std::isfinite(t) || !(t > last_t)) return false;
  if (filter && t < t_filter - config.max_stamp_lag) return false;  // stale
  last_t = t;
  return true;
}

FrameEstimate Odometry::Impl::estimate(double t) const {
  FrameEstimate e;
  e.t = t;
  e.mode = mode;
  const NavState& x = filter->state();
  e.T_world_body.linear() = x.R_world_body;
  e.T_world_body.translation() = x.p_world_body;
  e.v_world = x.v_world_body;
  e.pose_cov = filter->covariance().topLeftCorner<6, 6>();  // [rot, pos]
  e.valid = true;
  return e;
}

Odometry::Odometry(const OdometryConfig& config, const Extrinsics& extrinsics)
    : impl_(std::make_unique<Impl>(config, extrinsics)) {}

Odometry::~Odometry() = default;

void Odometry::add_imu(const sensors::ImuSample& sample) { impl_->add_imu(sample); }

std::optional<FrameEstimate> Odometry::add_lidar(const sensors::LidarScan& scan, LidarFrameReport* report) {
  LidarFrameReport local;
  return impl_->add_lidar(scan, report != nullptr ? *report : local);
}

std::optional<FrameEstimate> Odometry::add_radar(const sensors::RadarScan& scan, RadarFrameReport* report) {
  RadarFrameReport local;
  return impl_->add_radar(scan, report != nullptr ? *report : local);
}

Mode Odometry::mode() const { return impl_->mode; }
bool Odometry::initialized() const { return impl_->filter.has_value(); }
const OdometryCounters& Odometry::counters() const { return impl_->counters; }
std::size_t Odometry::lidar_map_size() const { return impl_->lidar_map.size(); }
std::size_t Odometry::radar_map_size() const { return impl_->radar_map.size(); }
std::size_t Odometry::map_memory_bytes() const {
  return impl_->lidar_map.memory_bytes() + impl_->radar_map.memory_bytes();
}

}  // namespace afrlio::fusion
