// Radar ego velocity from Doppler: accuracy and covariance consistency on crowded synthetic
// scans, determinism, adaptive RANSAC, standstill, ill-conditioned geometry, lever arm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "fusion/radar_ego_velocity.hpp"
#include "synthetic.hpp"

namespace afrlio::fusion {
namespace {

using test::RadarSceneConfig;

Eigen::Vector3d random_velocity(std::mt19937_64& rng, double max_speed) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector3d v(u(rng) * max_speed, u(rng) * max_speed, u(rng) * 0.3);
  return v;
}

TEST(RadarEgoVelocity, CrowdedSceneAccuracyAndConsistency) {
  std::mt19937_64 rng(1);
  RadarSceneConfig sc;
  sc.n_static = 150;
  sc.n_pedestrians = 10;
  sc.n_cars = 4;
  sc.points_per_car = 12;
  sc.n_clutter = 20;  // about 40% of the scan is not static
  EgoVelocityConfig cfg;
  double se = 0.0, nees = 0.0, se_floor = 0.0;
  const int trials = 300;
  int ok = 0;
  for (int k = 0; k < trials; ++k) {
    const Eigen::Vector3d v = random_velocity(rng, 8.0);
    const sensors::RadarScan scan = test::radar_scene(v, sc, rng, nullptr);
    const EgoVelocity est = estimate_ego_velocity(scan.points, cfg, rng);
    ASSERT_EQ(est.status, EgoVelocityStatus::kOk) << k;
    ++ok;
    const Eigen::Vector3d e = est.v_radar - v;
    se += e.squaredNorm();
    nees += e.dot(est.cov_radar.inverse() * e);
    se_floor += est.cov_radar.trace();  // what least squares on the static points alone achieves
    EXPECT_GT(est.inliers, 120);
  }
  const double rmse = std::sqrt(se / ok), floor = std::sqrt(se_floor / ok);
  std::printf("ego velocity RMSE %.4f m/s (noise floor %.4f m/s), mean NEES %.2f (3 expected)\n",
              rmse, floor, nees / ok);
  EXPECT_LT(rmse, 0.05);           // issue floor 0.10 m/s on a crowded scene
  EXPECT_LT(rmse, 1.3 * floor);    // robust: close to the static-only floor
  EXPECT_GT(nees / ok, 2.0);       // covariance consistent
  EXPECT_LT(nees / ok, 4.5);
}

TEST(RadarEgoVelocity, DeterministicForTheSameGenerator) {
  std::mt19937_64 data(3);
  const sensors::RadarScan scan = test::radar_scene(Eigen::Vector3d(3, -1, 0.1), {}, data, nullptr);
  std::mt19937_64 a(42), b(42), c(43);
  const EgoVelocity ea = estimate_ego_velocity(scan.points, {}, a);
  const EgoVelocity eb = estimate_ego_velocity(scan.points, {}, b);
  const EgoVelocity ec = estimate_ego_velocity(scan.points, {}, c);
  EXPECT_EQ(ea.v_radar, eb.v_radar);
  EXPECT_EQ(ea.iterations, eb.iterations);
  EXPECT_EQ(ea.inlier_mask, eb.inlier_mask);
  EXPECT_LT((ea.v_radar - ec.v_radar).norm(), 0.02);  // another seed, same consensus
}

TEST(RadarEgoVelocity, AdaptiveIterationCount) {
  std::mt19937_64 rng(5);
  EgoVelocityConfig cfg;
  RadarSceneConfig clean;
  clean.n_pedestrians = clean.n_cars = clean.n_clutter = 0;
  const sensors::RadarScan s1 = test::radar_scene(Eigen::Vector3d(2, 0, 0), clean, rng, nullptr);
  const EgoVelocity e1 = estimate_ego_velocity(s1.points, cfg, rng);
  ASSERT_EQ(e1.status, EgoVelocityStatus::kOk);
  // Nearly all inliers: N = log(1-p)/log(1-w^3) is tiny, so the minimum is run.
  EXPECT_EQ(e1.iterations, cfg.ransac_min_iterations);

  RadarSceneConfig dirty;
  dirty.n_static = 100;
  dirty.n_clutter = 100;  // about 40% inliers
  const sensors::RadarScan s2 = test::radar_scene(Eigen::Vector3d(2, 0, 0), dirty, rng, nullptr);
  const EgoVelocity e2 = estimate_ego_velocity(s2.points, cfg, rng);
  ASSERT_EQ(e2.status, EgoVelocityStatus::kOk);
  const double w = static_cast<double>(e2.inliers) / e2.gated;
  const int bound = static_cast<int>(std::ceil(std::log(1 - cfg.ransac_confidence) / std::log(1 - w * w * w)));
  EXPECT_GT(e2.iterations, cfg.ransac_min_iterations);
  EXPECT_LE(e2.iterations, std::max(bound * 2, cfg.ransac_min_iterations));  // best-so-far w <= final w
  EXPECT_LT((e2.v_radar - Eigen::Vector3d(2, 0, 0)).norm(), 0.08);
}

TEST(RadarEgoVelocity, Standstill) {
  std::mt19937_64 rng(7);
  RadarSceneConfig sc;  // pedestrians and cars keep moving around the robot
  const sensors::RadarScan scan = test::radar_scene(Eigen::Vector3d::Zero(), sc, rng, nullptr);
  const EgoVelocity e = estimate_ego_velocity(scan.points, {}, rng);
  EXPECT_EQ(e.status, EgoVelocityStatus::kStandstill);
  EXPECT_TRUE(e.valid());
  EXPECT_EQ(e.v_radar, Eigen::Vector3d::Zero());
  EXPECT_LT(e.cov_radar.diagonal().maxCoeff(), 1e-3);
  EXPECT_GT(e.cov_radar.diagonal().minCoeff(), 0.0);
  // Moving slowly but above the threshold: a real estimate.
  const sensors::RadarScan slow = test::radar_scene(Eigen::Vector3d(0.3, 0, 0), sc, rng, nullptr);
  const EgoVelocity es = estimate_ego_velocity(slow.points, {}, rng);
  EXPECT_EQ(es.status, EgoVelocityStatus::kOk);
  EXPECT_NEAR(es.v_radar.x(), 0.3, 0.03);
}

TEST(RadarEgoVelocity, RejectsIllConditionedGeometry) {
  std::mt19937_64 rng(9);
  const Eigen::Vector3d v(2.0, 0.5, 0.0);
  // A flat fan: every detection at zero elevation, so v_z is unobservable.
  sensors::RadarScan fan;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d x = test::radar_direction(rng, 70.0, 0.0) * (5.0 + i * 0.3);
    fan.points.push_back(test::radar_point(x, Eigen::Vector3d::Zero(), v, 0.02, rng));
  }
  const EgoVelocity e = estimate_ego_velocity(fan.points, {}, rng);
  EXPECT_EQ(e.status, EgoVelocityStatus::kIllConditioned);
  EXPECT_FALSE(e.valid());
  // A narrow cone (all within 1 deg): nothing is observable but the radial component.
  sensors::RadarScan cone;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d x = test::radar_direction(rng, 0.5, 0.5) * (5.0 + i * 0.3);
    cone.points.push_back(test::radar_point(x, Eigen::Vector3d::Zero(), v, 0.02, rng));
  }
  EXPECT_FALSE(estimate_ego_velocity(cone.points, {}, rng).valid());
}

TEST(RadarEgoVelocity, TooFewPointsAndNonFinite) {
  std::mt19937_64 rng(11);
  sensors::RadarScan scan;
  for (int i = 0; i < 4; ++i)
    scan.points.push_back(test::radar_point(test::radar_direction(rng) * 10, Eigen::Vector3d::Zero(),
                                            Eigen::Vector3d(1, 0, 0), 0.0, rng));
  EXPECT_EQ(estimate_ego_velocity(scan.points, {}, rng).status, EgoVelocityStatus::kTooFewPoints);
  EXPECT_EQ(estimate_ego_velocity({}, {}, rng).status, EgoVelocityStatus::kTooFewPoints);

  std::mt19937_64 data(12);
  sensors::RadarScan good = test::radar_scene(Eigen::Vector3d(1, 1, 0), {}, data, nullptr);
  sensors::RadarPoint bad;
  bad.x = std::numeric_limits<float>::quiet_NaN();
  good.points.push_back(bad);
  bad = sensors::RadarPoint{};  // at the origin: no line of sight
  good.points.push_back(bad);
  const EgoVelocity e = estimate_ego_velocity(good.points, {}, rng);
  ASSERT_EQ(e.status, EgoVelocityStatus::kOk);
  EXPECT_TRUE(e.v_radar.allFinite());
  EXPECT_EQ(e.inlier_mask.size(), good.points.size());
  EXPECT_EQ(e.inlier_mask.back(), 0);
}

TEST(RadarEgoVelocity, LeverArmCompensation) {
  std::mt19937_64 rng(13);
  Eigen::Isometry3d T_body_radar = Eigen::Isometry3d::Identity();
  T_body_radar.linear() = Eigen::AngleAxisd(30 * test::kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                          Eigen::AngleAxisd(-5 * test::kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T_body_radar.translation() = Eigen::Vector3d(0.8, 0.3, 0.4);
  const Eigen::Vector3d v_body(2.0, 0.1, 0.0), w_body(0.05, -0.02, 0.8);
  // The radar sees its own velocity: R_radar_body (v_body + w x p_body_radar).
  const Eigen::Vector3d v_radar = body_to_radar_velocity(v_body, T_body_radar, w_body);
  const Eigen::Vector3d expected =
      T_body_radar.linear().transpose() * (v_body + w_body.cross(T_body_radar.translation()));
  EXPECT_LT((v_radar - expected).norm(), 1e-12);
  EXPECT_GT((v_radar - T_body_radar.linear().transpose() * v_body).norm(), 0.5);  // lever arm matters

  double se = 0.0;
  for (int k = 0; k < 50; ++k) {
    const sensors::RadarScan scan = test::radar_scene(v_radar, {}, rng, nullptr);
    const EgoVelocity e = estimate_ego_velocity(scan.points, {}, rng);
    ASSERT_TRUE(e.valid());
    const Eigen::Matrix3d cov_w = 1e-4 * Eigen::Matrix3d::Identity();
    const BodyVelocity b = radar_to_body_velocity(e.v_radar, e.cov_radar, T_body_radar, w_body, cov_w);
    se += (b.v_body - v_body).squaredNorm();
    // Covariance: rotated radar covariance plus the lever-arm term [p]x cov_w [p]x^T.
    const Eigen::Vector3d p = T_body_radar.translation();
    Eigen::Matrix3d P;
    P << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
    const Eigen::Matrix3d R = T_body_radar.linear();
    EXPECT_LT((b.cov_body - (R * e.cov_radar * R.transpose() + P * cov_w * P.transpose())).norm(), 1e-12);
  }
  EXPECT_LT(std::sqrt(se / 50), 0.05);
}

TEST(RadarEgoVelocity, BadConfigThrows) {
  std::mt19937_64 rng(1);
  EgoVelocityConfig c;
  c.inlier_threshold = 0.0;
  EXPECT_THROW(estimate_ego_velocity({}, c, rng), std::invalid_argument);
  c = {};
  c.ransac_confidence = 1.0;
  EXPECT_THROW(estimate_ego_velocity({}, c, rng), std::invalid_argument);
  c = {};
  c.min_points = 2;
  EXPECT_THROW(estimate_ego_velocity({}, c, rng), std::invalid_argument);
}

}  // namespace
}  // namespace afrlio::fusion
