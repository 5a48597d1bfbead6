#include "fusion/submap_radar_model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

namespace afrlio::fusion {

RadarSubmapModel::RadarSubmapModel(const VoxelMap& map, const RadarMatchConfig& config)
    : map_(map), config_(config) {
  if (config.neighbours < 3 || config.neighbours > Neighbours::kMax) {
    throw std::invalid_argument("RadarSubmapModel: neighbours must be 3.." +
                                std::to_string(Neighbours::kMax) + ", got " +
                                std::to_string(config.neighbours) + ".");
  }
  if (!(config.max_neighbour_distance > 0.0) || !(config.range_sigma > 0.0) ||
      !(config.azimuth_sigma_deg > 0.0) || !(config.elevation_sigma_deg > 0.0) ||
      !(config.map_sigma > 0.0) || !(config.chi2_gate > 0.0) || !(config.information_scale > 0.0)) {
    throw std::invalid_argument(
        "RadarSubmapModel: distances, noise sigmas, chi2_gate and information_scale must be positive.");
  }
}

void RadarSubmapModel::clear() {
  points_.clear();
  matches_.clear();
  associated_ = false;
  matched_ = 0;
}

void RadarSubmapModel::set_scan(std::span<const Eigen::Vector3d> points_radar,
                                const Eigen::Isometry3d& T_body_radar) {
  clear();
  points_.reserve(points_radar.size());
  const Eigen::Matrix3d R_body_radar = T_body_radar.linear();
  const double s_r2 = config_.range_sigma * config_.range_sigma;
  const double s_az = config_.azimuth_sigma_deg * std::numbers::pi / 180.0;
  const double s_el = config_.elevation_sigma_deg * std::numbers::pi / 180.0;
  for (const Eigen::Vector3d& p : points_radar) {
    const double rho = p.norm();
    if (!std::isfinite(rho) || rho < 1e-3) continue;
    // Spherical basis at the detection: line of sight, azimuth and elevation directions.
    const Eigen::Vector3d u = p / rho;
    Eigen::Vector3d e_az = Eigen::Vector3d::UnitZ().cross(u);
    if (e_az.norm() < 1e-6) e_az = Eigen::Vector3d::UnitY();
    e_az.normalize();
    const Eigen::Vector3d e_el = u.cross(e_az);
    const Eigen::Matrix3d C_radar = s_r2 * u * u.transpose() +
                                    (rho * s_az) * (rho * s_az) * e_az * e_az.transpose() +
                                    (rho * s_el) * (rho * s_el) * e_el * e_el.transpose();
    points_.push_back(ScanPoint{T_body_radar * p, R_body_radar * C_radar * R_body_radar.transpose()});
  }
  matches_.assign(points_.size(), Match{});
}

Eigen::Vector3d RadarSubmapModel::residual(const NavState& x, const Eigen::Vector3d& p_body,
                                           const Eigen::Vector3d& mu, Eigen::Matrix<double, 3, 6>* J_r_pose) {
  if (J_r_pose != nullptr) {
    // R Exp(dtheta) p ~ R p - R hat(p) dtheta
    J_r_pose->leftCols<3>() = -x.R_world_body * so3::hat(p_body);
    J_r_pose->rightCols<3>().setIdentity();
  }
  return x.R_world_body * p_body + x.p_world_body - mu;
}

void RadarSubmapModel::associate(const NavState& x) {
  Neighbours nb;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    Match& m = matches_[i];
    m.valid = false;
    const Eigen::Vector3d q = x.R_world_body * points_[i].p_body + x.p_world_body;
    map_.knn(q, config_.neighbours, config_.max_neighbour_distance, nb);
    if (nb.count < 3) continue;
    Eigen::Vector3d mu = Eigen::Vector3d::Zero();
    for (int k = 0; k < nb.count; ++k) mu += nb.points[k].cast<double>();
    mu /= nb.count;
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (int k = 0; k < nb.count; ++k) {
      const Eigen::Vector3d d = nb.points[k].cast<double>() - mu;
      S.noalias() += d * d.transpose();
    }
    m.mu = mu;
    m.Sigma = S / (nb.count - 1);
    m.valid = true;
  }
  associated_at_ = x;
  associated_ = true;
}

void RadarSubmapModel::linearize(const NavState& x, int iteration, NormalEquations& eq) {
  matched_ = 0;
  if (points_.empty()) return;
  bool search = iteration == 0 || !associated_;
  if (!search) {
    const StateVector moved = x.boxminus(associated_at_);
    search = moved.segment<3>(StateIndex::kPos).norm() > config_.reassociate_translation ||
             moved.segment<3>(StateIndex::kRot).norm() > config_.reassociate_rotation;
  }
  if (search) associate(x);

  const double map_var = config_.map_sigma * config_.map_sigma;
  // First pass: gate; only a frame with enough matches contributes (a handful of matches in an
  // unmapped place would pull the pose towards whatever they happened to hit).
  int valid = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) valid += matches_[i].valid ? 1 : 0;
  if (valid < config_.min_matches) return;

  Eigen::Matrix<double, 3, 6> J;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Match& m = matches_[i];
    if (!m.valid) continue;
    const Eigen::Vector3d r = residual(x, points_[i].p_body, m.mu, &J);
    const Eigen::Matrix3d C = x.R_world_body * points_[i].C_body * x.R_world_body.transpose() + m.Sigma +
                              map_var * Eigen::Matrix3d::Identity();
    Eigen::LLT<Eigen::Matrix3d> llt(C);
    if (llt.info() != Eigen::Success) continue;
    const Eigen::Matrix3d info = llt.solve(Eigen::Matrix3d::Identity());
    if (!(r.dot(info * r) <= config_.chi2_gate)) continue;  // also NaN
    const Eigen::Matrix3d W = config_.information_scale * 0.5 * (info + info.transpose());
    eq.add_pose_block<3>(r, J, W);
    ++matched_;
  }
}

}  // namespace afrlio::fusion
