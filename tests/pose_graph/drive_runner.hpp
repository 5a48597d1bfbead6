#pragma once
// Feeds a synthetic drive to a Backend in time order and scores it against the truth.
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "fusion/pose_graph_backend.hpp"
#include "synthetic_drive.hpp"

namespace afrlio::test {

struct RunResult {
  std::vector<Eigen::Vector3d> fused;  // online estimate at every frame (correction * odometry)
  std::vector<Eigen::Vector3d> truth;
  std::vector<Eigen::Vector3d> odom;
  std::vector<double> t;
  std::vector<double> jump;                   // |C_k p_k - C_(k-1) p_k|: what the correction moved
  std::vector<fusion::GpsFixReport> reports;  // one per fix of the drive, same order
  std::vector<bool> outlier;
  double ape_rmse = 0.0;  // after a positions-only SE(3) Umeyama alignment
  // Absolute: the fused positions mapped to ENU with the back end's final alignment, against the
  // truth in ENU (what a user of the fix-corrected position sees); NaN without an alignment.
  double enu_rmse = 0.0;
};

// RMSE of the position error after aligning est to ref with a rigid transform (evo's `-a`).
inline double ape_rmse(const std::vector<Eigen::Vector3d>& est,
                       const std::vector<Eigen::Vector3d>& ref) {
  Eigen::Matrix3Xd a(3, est.size()), b(3, ref.size());
  for (std::size_t i = 0; i < est.size(); ++i) {
    a.col(static_cast<Eigen::Index>(i)) = est[i];
    b.col(static_cast<Eigen::Index>(i)) = ref[i];
  }
  const Eigen::Matrix4d T = Eigen::umeyama(a, b, false);
  double ss = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Eigen::Vector3d e = T.topLeftCorner<3, 3>() * est[i] + T.topRightCorner<3, 1>() - ref[i];
    ss += e.squaredNorm();
  }
  return std::sqrt(ss / static_cast<double>(est.size()));
}

inline RunResult run_drive(const Drive& d, const fusion::BackendConfig& config) {
  fusion::Backend backend(config);
  RunResult r;
  std::size_t next_fix = 0;
  Eigen::Isometry3d C_prev = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < d.odometry.size(); ++i) {
    const fusion::OdometrySample& s = d.odometry[i];
    while (next_fix < d.fixes.size() && d.fixes[next_fix].fix.t <= s.t) {
      backend.add_gps(d.fixes[next_fix].fix);
      ++next_fix;
    }
    backend.add_odometry(s);
    const Eigen::Isometry3d& C = backend.T_world_odom();
    const Eigen::Vector3d p = s.T_odom_body.translation();
    r.fused.push_back(C * p);
    r.truth.push_back(d.truth[i].T_world_body.translation());
    r.odom.push_back(p);
    r.t.push_back(s.t);
    r.jump.push_back(i == 0 ? 0.0 : (C * p - C_prev * p).norm());
    C_prev = C;
  }
  r.reports = backend.gps_reports();
  for (std::size_t j = 0; j < std::min(next_fix, d.fixes.size()); ++j)
    r.outlier.push_back(d.fixes[j].outlier);
  r.ape_rmse = ape_rmse(r.fused, r.truth);
  r.enu_rmse = std::nan("");
  if (const auto T_enu_world = backend.T_enu_world()) {
    double ss = 0.0;
    for (std::size_t i = 0; i < r.fused.size(); ++i)
      ss += ((*T_enu_world) * r.fused[i] - d.T_enu_world * r.truth[i]).squaredNorm();
    r.enu_rmse = std::sqrt(ss / static_cast<double>(r.fused.size()));
  }
  return r;
}

struct GateScore {
  int outliers = 0, outliers_caught = 0;  // caught: left out or down-weighted (weight < 1)
  int inliers = 0, inliers_accepted = 0;  // accepted: in the graph at any weight
  int inliers_normal = 0;
  double recall() const { return outliers ? double(outliers_caught) / outliers : 1.0; }
  double acceptance() const { return inliers ? double(inliers_accepted) / inliers : 1.0; }
};

// Fixes used for the alignment are not gated and are not scored.
inline GateScore score_gate(const RunResult& r) {
  GateScore s;
  for (std::size_t j = 0; j < r.reports.size() && j < r.outlier.size(); ++j) {
    const fusion::GpsFixReport& rep = r.reports[j];
    if (rep.used_for_alignment) continue;
    if (r.outlier[j]) {
      ++s.outliers;
      if (rep.weight < 1.0) ++s.outliers_caught;
    } else {
      ++s.inliers;
      if (rep.weight > 0.0) ++s.inliers_accepted;
      if (rep.cls == fusion::GpsClass::kNormal) ++s.inliers_normal;
    }
  }
  return s;
}

// Largest correction step over frames with t in [t0, t1].
inline double max_jump(const RunResult& r, double t0, double t1) {
  double m = 0.0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    if (r.t[i] >= t0 && r.t[i] <= t1) m = std::max(m, r.jump[i]);
  }
  return m;
}

}  // namespace afrlio::test
