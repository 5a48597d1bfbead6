#pragma once
// Radar ego velocity from Doppler (paper III-B, "the radar's Doppler velocity is used to
// preliminarily estimate the ego velocity ... further refined using a linear least squares").
// Model (anchors.md): for a static detection, doppler_i = -u_i . v_radar + noise, u_i the unit
// line of sight in the radar frame. Robust estimate: RANSAC on 3-point minimal samples with an
// adaptive iteration count, then least squares on the inliers; covariance (H^T H)^-1 sigma^2.
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fusion/preprocess_config.hpp"
#include "sensors/measurements.hpp"

namespace afrlio::fusion {

enum class EgoVelocityStatus : std::uint8_t {
  kOk,              // RANSAC + least squares
  kStandstill,      // median |doppler| below the standstill threshold: v = 0
  kTooFewPoints,    // fewer gated detections than config.min_points
  kNoConsensus,     // no sample reached the inlier count required
  kIllConditioned,  // H^T H of the inliers fails the condition / eigenvalue test
};

const char* to_string(EgoVelocityStatus status);

struct EgoVelocity {
  EgoVelocityStatus status = EgoVelocityStatus::kTooFewPoints;
  Eigen::Vector3d v_radar = Eigen::Vector3d::Zero();  // radar velocity in the radar frame, m/s
  Eigen::Matrix3d cov_radar = Eigen::Matrix3d::Identity();  // m^2/s^2
  double sigma = 0.0;          // residual standard deviation used for the covariance, m/s
  double condition_number = 0.0;  // of H^T H over the inliers
  int gated = 0;               // detections that passed the gates
  int inliers = 0;             // detections in the final least squares
  int iterations = 0;          // RANSAC iterations run
  std::vector<std::uint8_t> inlier_mask;  // per input point: 1 if in the final least squares

  // A velocity that can be used (least squares or standstill).
  bool valid() const {
    return status == EgoVelocityStatus::kOk || status == EgoVelocityStatus::kStandstill;
  }
};

// Estimates v_radar from one scan. All RANSAC draws come from rng. Throws std::invalid_argument
// on an inconsistent config. Non-finite detections are ignored.
EgoVelocity estimate_ego_velocity(std::span<const sensors::RadarPoint> points,
                                  const EgoVelocityConfig& config, std::mt19937_64& rng);

// The Doppler residual of one detection for a velocity: doppler + u . v_radar (0 when static).
double doppler_residual(const sensors::RadarPoint& point, const Eigen::Vector3d& v_radar);

struct BodyVelocity {
  Eigen::Vector3d v_body = Eigen::Vector3d::Zero();  // body-origin velocity, body frame
  Eigen::Matrix3d cov_body = Eigen::Matrix3d::Identity();
};

// Lever-arm compensation. The radar moves with v_radar = R_radar_body (v_body + w x p_body_radar),
// so v_body = R_body_radar v_radar - w_body x p_body_radar. cov_w_body is the covariance of the
// (bias-corrected) gyro rate; it enters through the lever arm: J_vbody_w = [p_body_radar]x.
BodyVelocity radar_to_body_velocity(const Eigen::Vector3d& v_radar,
                                    const Eigen::Matrix3d& cov_radar,
                                    const Eigen::Isometry3d& T_body_radar,
                                    const Eigen::Vector3d& w_body,
                                    const Eigen::Matrix3d& cov_w_body = Eigen::Matrix3d::Zero());

// The inverse: the radar-frame velocity expected for a body velocity and rate (for prediction).
Eigen::Vector3d body_to_radar_velocity(const Eigen::Vector3d& v_body,
                                       const Eigen::Isometry3d& T_body_radar,
                                       const Eigen::Vector3d& w_body);

// Validates a config; throws std::invalid_argument naming the field and value.
void validate(const EgoVelocityConfig& config);

}  // namespace afrlio::fusion
