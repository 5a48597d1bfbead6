// The 4D radar model in the real simulated world (issue 4): multipath ghosts behind a real tunnel
// wall and their share of a frame, and the Doppler of static detections against the bridge's
// truth. Seeds fixed; tolerances from the sample sizes (stated beside each check).
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "tests/sensors_world/world_run.hpp"

namespace {

using namespace afrlio;
using worldtest::record;
using worldtest::SensorMask;

// tunnel_gnss.yaml: a tunnel from x = 150 to 550 m, inner half-width 5 m, height 6 m, walls
// 0.5 m thick. Frames with the radar between 170 and 530 m see only the tunnel's inside.
constexpr double kTunnelIn = 170.0, kTunnelOut = 530.0;
constexpr double kHalfWidth = 5.0, kHeight = 6.0, kWall = 0.5;

Eigen::Isometry3d T_world_radar(const worldtest::RadarRecord& f, const sim::SensorRig& rig) {
  return f.body.T_world_body() * rig.T_body_radar;
}

Eigen::Vector3d v_radar_in_radar(const worldtest::RadarRecord& f, const sim::SensorRig& rig) {
  const Eigen::Matrix3d R_world_body = f.body.q_world_body.toRotationMatrix();
  const Eigen::Vector3d v_world =
      f.body.v_world + R_world_body * f.body.w_body.cross(rig.T_body_radar.translation());
  return T_world_radar(f, rig).linear().transpose() * v_world;
}

TEST(RadarWorld, TunnelGhostsLieBehindTheWallsAndAreAMinority) {
  // 12 m/s from x = 0: the radar is inside the tunnel from about t = 19 s.
  const auto rec = record("tunnel_gnss.yaml", 15, 32.0, {false, false, true, false}, 0.0);
  int frames = 0;
  long points = 0, ghosts = 0, ghosts_outside = 0, static_outside = 0, statics = 0;
  double max_frame_share = 0.0;
  for (const auto& f : rec.radar) {
    const Eigen::Isometry3d T = T_world_radar(f, rec.rig);
    const double x = T.translation().x();
    if (x < kTunnelIn || x > kTunnelOut) continue;
    ++frames;
    long frame_ghosts = 0;
    for (std::size_t i = 0; i < f.scan.points.size(); ++i) {
      const auto& p = f.scan.points[i];
      const Eigen::Vector3d w = T * Eigen::Vector3d(p.x, p.y, p.z);
      // Beyond the wall's outer face (or the roof's), 0.5 m of noise allowed.
      const bool outside = std::abs(w.y()) > kHalfWidth + kWall + 0.5 ||
                           w.z() > kHeight + kWall + 0.5 || w.z() < -0.5;
      const auto label = f.truth.points[i].label;
      if (label == sensors::RadarLabel::kGhost) {
        ++frame_ghosts;
        if (outside) ++ghosts_outside;
      } else if (label == sensors::RadarLabel::kStatic) {
        ++statics;
        if (outside && w.x() < 550.0) ++static_outside;
      }
    }
    points += static_cast<long>(f.scan.points.size());
    ghosts += frame_ghosts;
    if (!f.scan.points.empty())
      max_frame_share = std::max(max_frame_share,
                                 static_cast<double>(frame_ghosts) / f.scan.points.size());
  }
  ASSERT_GE(frames, 80);  // about 11 s of 10 Hz frames inside
  const double share = static_cast<double>(ghosts) / points;
  std::printf("tunnel_gnss seed 15: %d frames inside, %.1f points/frame, %.1f ghosts/frame "
              "(%.1f%%), %.1f%% of ghosts beyond the wall, max frame share %.1f%%\n",
              frames, static_cast<double>(points) / frames, static_cast<double>(ghosts) / frames,
              100.0 * share, 100.0 * ghosts_outside / std::max<long>(ghosts, 1),
              100.0 * max_frame_share);
  // Ghosts exist and most of them are mirror images beyond a wall (the rest: images of the
  // ground or the far wall seen through the roof's mirror, inside the tube).
  EXPECT_GT(ghosts_outside, frames);  // at least one per frame on average
  EXPECT_GT(static_cast<double>(ghosts_outside) / ghosts, 0.5);
  // A plausible minority (5..20% of the detections over ~1e4 points: the binomial error of the
  // share is below 0.5%).
  EXPECT_GE(share, 0.05);
  EXPECT_LE(share, 0.20);
  EXPECT_LT(max_frame_share, 0.3);
  // Direct returns of the static tube do not leak through the walls.
  EXPECT_LT(static_cast<double>(static_outside) / std::max<long>(statics, 1), 0.01);
}

TEST(RadarWorld, StaticDopplerIsMinusVelocityAlongTheLineOfSight) {
  // mixed_dynamic.yaml: a street with a turn (t about 25-30 s), so the ego velocity varies in
  // direction and the body rotates (lever arm).
  const auto rec = record("mixed_dynamic.yaml", 21, 34.0, {false, false, true, false}, 3.0);
  ASSERT_GE(rec.radar.size(), 300u);
  // Per static point: measured Doppler minus -v.u with u from the reported (noisy) position,
  // and minus the model's noise-free Doppler.
  std::vector<double> res_truth, res_geometry;
  double max_truth_gap = 0.0;
  for (const auto& f : rec.radar) {
    const Eigen::Vector3d v = v_radar_in_radar(f, rec.rig);
    for (std::size_t i = 0; i < f.scan.points.size(); ++i) {
      if (f.truth.points[i].label != sensors::RadarLabel::kStatic) continue;
      const auto& p = f.scan.points[i];
      const Eigen::Vector3d u = Eigen::Vector3d(p.x, p.y, p.z).normalized();
      res_geometry.push_back(p.doppler + v.dot(u));
      res_truth.push_back(p.doppler - f.truth.points[i].doppler_true);
      // The label's noise-free Doppler is -v.u of the noise-free direction: within |v| times the
      // angle noise of the reported one (a few degrees at the lowest SNR).
      max_truth_gap = std::max(max_truth_gap,
                               std::abs(f.truth.points[i].doppler_true + v.dot(u)) /
                                   std::max(v.norm(), 1e-3));
    }
  }
  ASSERT_GE(res_truth.size(), 5000u);
  auto stats = [](const std::vector<double>& r, double& mean, double& rms, double& p95) {
    double s = 0.0, s2 = 0.0;
    for (double x : r) s += x, s2 += x * x;
    mean = s / r.size();
    rms = std::sqrt(s2 / r.size());
    std::vector<double> a;
    for (double x : r) a.push_back(std::abs(x));
    std::nth_element(a.begin(), a.begin() + a.size() * 95 / 100, a.end());
    p95 = a[a.size() * 95 / 100];
  };
  double m1, rms1, p1, m2, rms2, p2;
  stats(res_truth, m1, rms1, p1);
  stats(res_geometry, m2, rms2, p2);
  std::printf("mixed_dynamic seed 21: %zu static detections; Doppler - truth: mean %.4f rms %.4f p95 "
              "%.4f m/s; Doppler + v.u(reported): mean %.4f rms %.4f p95 %.4f m/s; max "
              "|truth + v.u| / |v| %.3f\n",
              res_truth.size(), m1, rms1, p1, m2, rms2, p2, max_truth_gap);
  // Noise: 0.05 m/s floor, sqrt(0.01 * 0.5 / SNR + 0.05^2) overall: rms within [0.05, 0.08].
  // Unbiased: |mean| under 4 standard errors (rms / sqrt(n) < 1e-3).
  EXPECT_LT(std::abs(m1), 4.0 * rms1 / std::sqrt(static_cast<double>(res_truth.size())));
  EXPECT_GT(rms1, 0.045);
  EXPECT_LT(rms1, 0.09);
  // Against the truth geometry (angle noise included): unbiased, 95% within 0.25 m/s.
  EXPECT_LT(std::abs(m2), 0.01);
  EXPECT_LT(p2, 0.25);
  EXPECT_LT(max_truth_gap, 0.2);  // the model's Doppler is -v.u of the true line of sight
}

}  // namespace
