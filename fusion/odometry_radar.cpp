// Radar frames in the odometry front end: ego velocity and static / dynamic / noise split
// (paper III-B, equation 1), the dynamic points kept for the next LiDAR scan, the iterated update
// with the static points against the radar submap and the Doppler ego velocity as a velocity
// measurement (issue 6, item 5), and the radar submap insertion at the filter's pose (item 7).
#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "fusion/odometry_impl.hpp"

namespace afrlio::fusion {
namespace {

// Below this many radar-map points the frame's geometry is not matched (Doppler only).
constexpr std::size_t kMinRadarMapPoints = 30;

bool finite_point(const sensors::RadarPoint& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.doppler) &&
         std::isfinite(p.snr);
}

}  // namespace

std::optional<FrameEstimate> Odometry::Impl::add_radar(const sensors::RadarScan& scan,
                                                       RadarFrameReport& report) {
  report = RadarFrameReport{};
  report.t = scan.t;
  report.point_class.assign(scan.points.size(), static_cast<std::uint8_t>(RadarPointClass::kNoise));
  if (!accept_stamp(scan.t, last_radar_t)) {
    ++counters.radar_rejected;
    return std::nullopt;
  }
  if (!filter) return std::nullopt;
  if (scan.points.empty()) ++counters.radar_empty;
  const double t = std::max(scan.t, t_filter);
  propagate_to(t);
  if (uses_radar()) {
    try {
      process_radar(scan, report);
    } catch (const std::exception&) {
      ++counters.radar_errors;
      dynamic_radar.valid = false;
    }
    guard_filter();
  }
  return estimate(t);
}

double Odometry::Impl::doppler_nis(const RadarVelocityMeasurement& z) const {
  // Innovation r with S = H P H^T + C (C: the ego velocity's covariance with its floor, as the
  // update uses it; fusion/doppler_velocity_model.hpp).
  Eigen::Matrix<double, 3, kStateDim> H;
  const Eigen::Vector3d r = doppler_velocity_residual(filter->state(), z, extrinsics.T_body_radar, &H);
  const Eigen::Matrix3d S = H * filter->covariance() * H.transpose() + z.covariance +
                            config.doppler.min_variance * Eigen::Matrix3d::Identity();
  const Eigen::LLT<Eigen::Matrix3d> llt(S);
  if (llt.info() != Eigen::Success || !r.allFinite()) return std::numeric_limits<double>::infinity();
  return r.dot(llt.solve(r));
}

bool Odometry::Impl::gate_doppler(const RadarVelocityMeasurement& z, std::size_t n_static) {
  const double gate = config.doppler_chi2_gate;
  const double nis = doppler_nis(z);
  if (nis <= gate) {
    doppler_rejected_in_row = 0;
    return true;
  }
  ++doppler_rejected_in_row;
  const int readmit = config.doppler_readmit_after;
  if (readmit <= 0 || doppler_rejected_in_row < readmit || !std::isfinite(nis) ||
      n_static < static_cast<std::size_t>(std::max(config.doppler_readmit_min_points, 0))) {
    return false;
  }
  const double max_variance = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(z.covariance,
                                                                             Eigen::EigenvaluesOnly)
                                  .eigenvalues()
                                  .maxCoeff();
  const double max_sigma = config.doppler_readmit_max_sigma;
  if (!(max_variance <= max_sigma * max_sigma)) return false;
  // The filter is wrong: scale the rows and columns of the attitude and velocity blocks by
  // sqrt(NIS / gate) (P stays positive definite: P' = D P D), so that the innovation it
  // predicts covers the one observed, and use the measurement.
  StateMatrix P = filter->covariance();
  const double s = std::sqrt(std::min(nis / gate, config.doppler_readmit_max_inflation));
  for (int k = 0; k < 3; ++k) {
    for (int idx : {StateIndex::kRot + k, StateIndex::kVel + k}) {
      P.row(idx) *= s;
      P.col(idx) *= s;
    }
  }
  filter->reset(filter->state(), 0.5 * (P + P.transpose()));
  doppler_rejected_in_row = 0;
  ++counters.doppler_readmitted;
  return true;
}

void Odometry::Impl::process_radar(const sensors::RadarScan& scan, RadarFrameReport& report) {
  // Non-finite detections are dropped (counted); the rest keep their input index.
  radar_clean.t = scan.t;
  radar_clean.points.clear();
  radar_index.clear();
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    if (!finite_point(scan.points[i])) {
      ++counters.nan_points;
      continue;
    }
    radar_clean.points.push_back(scan.points[i]);
    radar_index.push_back(static_cast<int>(i));
  }

  const NavState& x = filter->state();
  const Eigen::Vector3d w_body = last_imu.gyro - x.b_gyro;
  const Eigen::Vector3d v_predicted =
      body_to_radar_velocity(x.R_world_body.transpose() * x.v_world_body, extrinsics.T_body_radar, w_body);
  RadarFrame frame = radar_preprocessor.process(radar_clean, w_body, Eigen::Matrix3d::Zero(), v_predicted);
  // Tracks of the dynamic targets at the predicted pose: they claim what one frame misses.
  radar_tracker.update(radar_clean, frame, Eigen::Translation3d(x.p_world_body) * Eigen::Quaterniond(x.R_world_body) *
                                               extrinsics.T_body_radar);

  const RadarSegmentation& seg = frame.segmentation;
  for (std::size_t j = 0; j < seg.classes.size() && j < radar_index.size(); ++j) {
    report.point_class[static_cast<std::size_t>(radar_index[j])] = static_cast<std::uint8_t>(seg.classes[j]);
  }
  report.n_static = seg.static_indices.size();
  report.n_dynamic = seg.dynamic_indices.size();
  report.n_noise = seg.noise_indices.size();
  report.ego_velocity_valid = frame.ego.valid();
  if (frame.ego.valid()) {
    report.v_radar = frame.ego.v_radar;
    report.v_radar_cov = frame.ego.cov_radar;
  }

  // Dynamic points for the next LiDAR scan (equation 2).
  dynamic_radar.valid = frame.segmented;
  dynamic_radar.t = scan.t;
  dynamic_radar.scan = radar_clean;
  dynamic_radar.indices = seg.dynamic_indices;
  dynamic_radar.cluster = seg.cluster;
  dynamic_radar.radial_speed = seg.radial_speed;

  radar_static.clear();
  if (frame.segmented) {
    for (int i : seg.static_indices) {
      const sensors::RadarPoint& p = radar_clean.points[static_cast<std::size_t>(i)];
      radar_static.emplace_back(p.x, p.y, p.z);
    }
  }

  if (radar_updates()) {
    std::array<MeasurementModel*, 2> models{nullptr, nullptr};
    // The radar submap sees the geometry the LiDAR found degenerate (a tunnel's walls): its
    // residuals carry no information along the axis either, only the frontier bias of the
    // neighbourhood means (the map lies behind the detections ahead: it dragged the axial
    // position back by 1.4 m over tunnel_gnss's 400 m), so they are projected off the LiDAR's
    // degenerate directions and the Doppler ego velocity alone observes them
    // (OdometryConfig::radar_mode_lidar_subspace).
    std::optional<WellConditionedModel> radar_well_conditioned;
    if (radar_map.size() >= kMinRadarMapPoints && !radar_static.empty()) {
      radar_model.set_scan(radar_static, extrinsics.T_body_radar);
      models[0] = &radar_model;
      const bool project = config.method == Method::kAfrlio && mode == Mode::kRadar &&
                           scene_degenerate.count > 0 && scan.t - scene_degenerate_t <= config.lidar_subspace_max_age;
      if (project) models[0] = &radar_well_conditioned.emplace(radar_model, scene_degenerate);
    }
    doppler.clear();
    if (frame.ego.valid()) {
      RadarVelocityMeasurement z;
      z.v_radar = frame.ego.v_radar;
      z.covariance = 0.5 * (frame.ego.cov_radar + frame.ego.cov_radar.transpose());
      z.gyro = last_imu.gyro;
      if (gate_doppler(z, seg.static_indices.size())) {
        doppler.set_measurement(z);
        models[1] = &doppler;
        report.doppler_used = true;
      } else {
        ++counters.doppler_rejected;
      }
    }
    if (models[0] != nullptr || models[1] != nullptr) {
      const UpdateReport u = filter->update(models);
      report.update_applied = u.applied;
      report.matched = models[0] != nullptr ? radar_model.matched() : 0;
    }
  }

  // The radar submap, built at the filter's pose in every mode (pre-construction, item 7).
  if (!radar_static.empty()) {
    const NavState& xu = filter->state();
    const Eigen::Matrix3d R_world_radar = xu.R_world_body * extrinsics.T_body_radar.linear();
    const Eigen::Vector3d p_world_radar =
        xu.R_world_body * extrinsics.T_body_radar.translation() + xu.p_world_body;
    world_points.resize(radar_static.size());
    for (std::size_t i = 0; i < radar_static.size(); ++i) world_points[i] = R_world_radar * radar_static[i] + p_world_radar;
    radar_map.insert(world_points);
    radar_map.update_region(xu.p_world_body);
  }
}

}  // namespace afrlio::fusion
