// Static / dynamic / noise split (equation 1) on crowded synthetic scans: disjoint sets covering
// the scan, dynamic precision and recall, clutter and ground ghosts as noise, the whole pipeline.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <set>

#include "fusion/radar_segmentation.hpp"
#include "synthetic.hpp"

namespace afrlio::fusion {
namespace {

using test::RadarTruth;

Eigen::Isometry3d radar_mount(double height) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.3, 0.0, height);
  return T;
}

void expect_partition(const RadarSegmentation& s, std::size_t n) {
  ASSERT_EQ(s.classes.size(), n);
  std::vector<int> seen(n, 0);
  for (int i : s.static_indices) {
    ++seen[i];
    EXPECT_EQ(s.classes[i], RadarPointClass::kStatic);
  }
  for (int i : s.dynamic_indices) {
    ++seen[i];
    EXPECT_EQ(s.classes[i], RadarPointClass::kDynamic);
    EXPECT_GE(s.cluster[i], 0);
    EXPECT_LT(s.cluster[i], s.num_dynamic_clusters);
  }
  for (int i : s.noise_indices) {
    ++seen[i];
    EXPECT_EQ(s.classes[i], RadarPointClass::kNoise);
  }
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(seen[i], 1) << "point " << i;  // R = R^S u R^D u R^N, disjoint
}

struct Counts {
  int tp = 0, fp = 0, fn = 0, detectable_fn = 0, detectable = 0;
  int clutter = 0, clutter_noise = 0, ghosts = 0, ghosts_noise = 0;
  double precision() const { return tp + fp ? double(tp) / (tp + fp) : 1.0; }
  double recall() const { return tp + fn ? double(tp) / (tp + fn) : 1.0; }
};

void score(const RadarSegmentation& s, const sensors::RadarScan& scan, const test::RadarSceneTruth& t,
           const Eigen::Vector3d& v_radar, Counts& c) {
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const bool dyn = s.classes[i] == RadarPointClass::kDynamic;
    const bool truth_dyn = t.kind[i] == RadarTruth::kDynamic;
    c.tp += dyn && truth_dyn;
    c.fp += dyn && !truth_dyn;
    c.fn += !dyn && truth_dyn;
    if (truth_dyn) {
      // Detectable from Doppler at all: its radial speed exceeds the static gate by 2 sigma.
      const double radial = std::abs(doppler_residual(scan.points[i], v_radar));
      if (radial > 0.25) {
        ++c.detectable;
        c.detectable_fn += !dyn;
      }
    }
    if (t.kind[i] == RadarTruth::kClutter) {
      ++c.clutter;
      c.clutter_noise += s.classes[i] == RadarPointClass::kNoise;
    }
    if (t.kind[i] == RadarTruth::kGhost) {
      ++c.ghosts;
      c.ghosts_noise += s.classes[i] == RadarPointClass::kNoise;
    }
  }
}

TEST(RadarSegmentation, CrowdedScenePrecisionRecall) {
  std::mt19937_64 rng(21);
  test::RadarSceneConfig sc;
  sc.n_static = 180;
  sc.n_pedestrians = 8;
  sc.points_per_pedestrian = 5;
  sc.n_cars = 3;
  sc.n_clutter = 15;
  sc.n_ghosts = 15;
  sc.radar_height = 0.6;
  RadarSegmentationConfig cfg;
  cfg.ground_z_body = -0.3;
  const Eigen::Isometry3d T_body_radar = radar_mount(0.3);  // radar 0.6 m above the ground
  Counts c;
  for (int trial = 0; trial < 200; ++trial) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Eigen::Vector3d v(2.0 + 4.0 * u(rng), 1.0 * u(rng), 0.05 * u(rng));
    test::RadarSceneTruth truth;
    const sensors::RadarScan scan = test::radar_scene(v, sc, rng, &truth);
    const RadarSegmentation s = segment_radar(scan.points, v, T_body_radar, cfg);
    expect_partition(s, scan.points.size());
    score(s, scan, truth, v, c);
  }
  std::printf("dynamic precision %.3f recall %.3f (recall of Doppler-detectable points %.3f), "
              "clutter as noise %.3f, ghosts as noise %.3f\n",
              c.precision(), c.recall(), 1.0 - double(c.detectable_fn) / c.detectable,
              double(c.clutter_noise) / c.clutter, double(c.ghosts_noise) / c.ghosts);
  EXPECT_GE(c.precision(), 0.95);
  EXPECT_GE(c.recall(), 0.9);
  EXPECT_GE(1.0 - double(c.detectable_fn) / c.detectable, 0.95);
  EXPECT_GE(double(c.clutter_noise) / c.clutter, 0.95);
  EXPECT_GE(double(c.ghosts_noise) / c.ghosts, 0.95);
}

TEST(RadarSegmentation, SparsePedestriansAndCrowds) {
  // Two or three detections per pedestrian, plenty of clutter: still found, still precise.
  std::mt19937_64 rng(31);
  test::RadarSceneConfig sc;
  sc.n_static = 150;
  sc.n_pedestrians = 10;
  sc.n_cars = 0;
  sc.n_clutter = 40;
  const Eigen::Isometry3d T_body_radar = radar_mount(0.3);
  Counts c;
  for (int trial = 0; trial < 200; ++trial) {
    sc.points_per_pedestrian = 2 + trial % 2;
    const Eigen::Vector3d v(3.0, 0.2, 0.0);
    test::RadarSceneTruth truth;
    const sensors::RadarScan scan = test::radar_scene(v, sc, rng, &truth);
    const RadarSegmentation s = segment_radar(scan.points, v, T_body_radar, {});
    expect_partition(s, scan.points.size());
    score(s, scan, truth, v, c);
  }
  std::printf("sparse pedestrians: precision %.3f recall %.3f (Doppler-detectable %.3f), clutter as noise %.3f\n",
              c.precision(), c.recall(), 1.0 - double(c.detectable_fn) / c.detectable,
              double(c.clutter_noise) / c.clutter);
  EXPECT_GE(c.precision(), 0.9);
  EXPECT_GE(1.0 - double(c.detectable_fn) / c.detectable, 0.9);
  EXPECT_GE(double(c.clutter_noise) / c.clutter, 0.95);
}

TEST(RadarSegmentation, TwoPedestriansPassingEachOther) {
  // Side by side 0.7 m apart, walking in opposite directions: one dense DBSCAN cluster that one
  // velocity cannot explain, split into the two bodies.
  std::mt19937_64 rng(12);
  const Eigen::Vector3d v(2, 0, 0);
  sensors::RadarScan scan;
  for (int i = 0; i < 80; ++i)
    scan.points.push_back(test::radar_point(test::radar_direction(rng) * 25, Eigen::Vector3d::Zero(), v, 0.03, rng));
  for (int i = 0; i < 4; ++i) {
    scan.points.push_back(test::radar_point(Eigen::Vector3d(9.0, 1.0, -0.2 + 0.3 * i), Eigen::Vector3d(1.4, 0, 0), v, 0.03, rng));
    scan.points.push_back(test::radar_point(Eigen::Vector3d(9.2, 1.7, -0.2 + 0.3 * i), Eigen::Vector3d(-1.4, 0, 0), v, 0.03, rng));
  }
  const RadarSegmentation s = segment_radar(scan.points, v, radar_mount(0.3), {});
  expect_partition(s, scan.points.size());
  EXPECT_EQ(s.num_dynamic_clusters, 2);
  std::set<int> a, b;
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.classes[80 + 2 * i], RadarPointClass::kDynamic);
    EXPECT_EQ(s.classes[81 + 2 * i], RadarPointClass::kDynamic);
    a.insert(s.cluster[80 + 2 * i]);
    b.insert(s.cluster[81 + 2 * i]);
  }
  EXPECT_EQ(a.size(), 1u);
  EXPECT_EQ(b.size(), 1u);
  EXPECT_NE(*a.begin(), *b.begin());
}

TEST(RadarSegmentation, InconsistentClusterIsNoise) {
  std::mt19937_64 rng(4);
  const Eigen::Vector3d v(3, 0, 0);
  sensors::RadarScan scan;
  for (int i = 0; i < 60; ++i)
    scan.points.push_back(test::radar_point(test::radar_direction(rng) * 20, Eigen::Vector3d::Zero(), v, 0.02, rng));
  // A dense blob whose Doppler is scattered: dense but not one moving body.
  for (int i = 0; i < 8; ++i) {
    sensors::RadarPoint p = test::radar_point(Eigen::Vector3d(10, 2 + 0.1 * i, 0.5), Eigen::Vector3d::Zero(), v, 0, rng);
    p.doppler += (i % 2 ? 1.0f : -1.0f) * (0.6f + 0.3f * i);
    scan.points.push_back(p);
  }
  // A dense blob moving consistently at 1.3 m/s toward the radar.
  for (int i = 0; i < 4; ++i)
    scan.points.push_back(test::radar_point(Eigen::Vector3d(12, -3 + 0.15 * i, 0.2 * i), Eigen::Vector3d(-1.3, 0, 0), v, 0.03, rng));
  const RadarSegmentation s = segment_radar(scan.points, v, radar_mount(0.3), {});
  expect_partition(s, scan.points.size());
  for (int i = 60; i < 68; ++i) EXPECT_EQ(s.classes[i], RadarPointClass::kNoise) << i;
  for (int i = 68; i < 72; ++i) EXPECT_EQ(s.classes[i], RadarPointClass::kDynamic) << i;
  EXPECT_EQ(s.num_dynamic_clusters, 1);
  EXPECT_NEAR(s.radial_speed[70], -1.3 * Eigen::Vector3d(12, -3 + 0.3, 0.4).normalized().x(), 0.1);
}

TEST(RadarSegmentation, PipelineRefinesAndCompensatesLeverArm) {
  std::mt19937_64 rng(8);
  Eigen::Isometry3d T_body_radar = radar_mount(0.3);
  T_body_radar.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d v_body(2.5, 0.0, 0.0), w_body(0, 0, 0.6);
  const Eigen::Vector3d v_radar = body_to_radar_velocity(v_body, T_body_radar, w_body);
  test::RadarSceneConfig sc;
  sc.n_ghosts = 20;
  RadarPreprocessConfig cfg;
  RadarPreprocessor pre(cfg, T_body_radar);
  double se = 0.0;
  for (int k = 0; k < 50; ++k) {
    sensors::RadarScan scan = test::radar_scene(v_radar, sc, rng, nullptr);
    scan.t = 100.0 + 0.1 * k;
    const RadarFrame f = pre.process(scan, w_body);
    ASSERT_TRUE(f.segmented);
    ASSERT_EQ(f.ego.status, EgoVelocityStatus::kOk);
    expect_partition(f.segmentation, scan.points.size());
    se += (f.body.v_body - v_body).squaredNorm();
    // Deterministic per frame: the same scan and stamp give the same result.
    const RadarFrame g = pre.process(scan, w_body);
    EXPECT_EQ(f.ego.v_radar, g.ego.v_radar);
    EXPECT_EQ(f.segmentation.classes, g.segmentation.classes);
    // The refinement used exactly the static set.
    int n_mask = 0;
    for (auto m : f.ego.inlier_mask) n_mask += m;
    EXPECT_EQ(n_mask, static_cast<int>(f.segmentation.static_indices.size()));
  }
  EXPECT_LT(std::sqrt(se / 50), 0.05);
}

TEST(RadarSegmentation, NoVelocityMeansAllNoiseUnlessAFallbackIsGiven) {
  std::mt19937_64 rng(6);
  sensors::RadarScan scan;  // a flat fan: ego velocity ill-conditioned
  const Eigen::Vector3d v(2, 0, 0);
  for (int i = 0; i < 50; ++i)
    scan.points.push_back(test::radar_point(test::radar_direction(rng, 60, 0) * 15, Eigen::Vector3d::Zero(), v, 0.02, rng));
  RadarPreprocessor pre({}, radar_mount(0.3));
  const RadarFrame f = pre.process(scan, Eigen::Vector3d::Zero());
  EXPECT_FALSE(f.segmented);
  EXPECT_FALSE(f.ego.valid());
  expect_partition(f.segmentation, scan.points.size());
  EXPECT_EQ(f.segmentation.noise_indices.size(), scan.points.size());
  const RadarFrame g = pre.process(scan, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero(), v);
  EXPECT_TRUE(g.segmented);
  EXPECT_GE(g.segmentation.static_indices.size(), 45u);
}

TEST(RadarSegmentation, BadInputThrows) {
  RadarSegmentationConfig c;
  c.static_gate = 0.0;
  EXPECT_THROW(segment_radar({}, Eigen::Vector3d::Zero(), Eigen::Isometry3d::Identity(), c), std::invalid_argument);
  EXPECT_THROW(segment_radar({}, Eigen::Vector3d::Constant(NAN), Eigen::Isometry3d::Identity(), {}),
               std::invalid_argument);
  const std::vector<int> bad = {3};
  EXPECT_THROW(refine_ego_velocity({}, bad, {}), std::invalid_argument);
}

}  // namespace
}  // namespace afrlio::fusion
