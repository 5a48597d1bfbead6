// Radar-assisted dynamic-point removal (equation 2) on a VLP-16 scan of walking pedestrians seen
// by the radar as two or three detections each: the whole pedestrian goes, walls and ground stay.
#include <gtest/gtest.h>

#include <cstdio>

#include "fusion/deskew.hpp"
#include "fusion/dynamic_removal.hpp"
#include "fusion/radar_segmentation.hpp"
#include "motions.hpp"
#include "synthetic.hpp"

namespace afrlio::fusion {
namespace {

Eigen::Isometry3d mount(double x, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 0.0, z);
  return T;
}

struct Pedestrian {
  Eigen::Vector2d start;  // world xy of the box centre at t = 0
  Eigen::Vector2d velocity;
};

struct World {
  test::Scene scene;
  std::vector<Pedestrian> people;
};

test::Box pedestrian_box(const Pedestrian& p, int id) {
  test::Box b;
  b.lo = Eigen::Vector3d(p.start.x() - 0.3, p.start.y() - 0.3, 0.0);
  b.hi = Eigen::Vector3d(p.start.x() + 0.3, p.start.y() + 0.3, 1.8);
  b.velocity = Eigen::Vector3d(p.velocity.x(), p.velocity.y(), 0.0);
  b.id = id;
  return b;
}

World street(double t_scan) {
  World w;
  w.scene.ground_z = 0.0;
  w.scene.boxes.push_back(test::static_box({-30, 6, 0}, {60, 7, 5}, 1));     // building left
  w.scene.boxes.push_back(test::static_box({-30, -8, 0}, {60, -7, 5}, 2));   // building right
  w.scene.boxes.push_back(test::static_box({14, -3, 0}, {15, -2, 1.0}, 3));  // a low bollard block
  // Pedestrians in the radar's field of view, positioned for the scan time, one of them close to
  // the building, one next to the bollard; one more behind the robot (outside the radar's view).
  const std::vector<Pedestrian> people = {
      {{8.0, 3.0}, {0.0, -1.4}},  {{12.0, -5.0}, {1.2, 0.6}}, {{6.5, -1.5}, {-1.3, 0.3}},
      {{20.0, 5.4}, {-1.4, 0.0}}, {{15.5, -2.0}, {0.3, 1.3}}, {{-6.0, 1.0}, {1.0, 0.0}}};
  for (std::size_t k = 0; k < people.size(); ++k) {
    Pedestrian p = people[k];
    p.start -= p.velocity * t_scan;  // so that it stands at the listed place at t_scan
    w.people.push_back(p);
    w.scene.boxes.push_back(pedestrian_box(p, 100 + static_cast<int>(k)));
  }
  return w;
}

// Two or three radar detections on the side of each pedestrian facing the radar, at random
// heights, with range and angle noise; Doppler from the pedestrian's velocity.
sensors::RadarScan radar_of(const World& w, const test::Motion& m, double t, const Eigen::Isometry3d& T_br,
                            std::mt19937_64& rng, std::vector<int>& cluster, std::vector<double>& speed,
                            std::vector<int>& indices) {
  sensors::RadarScan scan;
  scan.t = t;
  std::uniform_real_distribution<double> h(0.4, 1.6), u(-1, 1);
  const Eigen::Isometry3d T_wr = test::T_world_body(m, t) * T_br;
  const Eigen::Vector3d v_radar = T_wr.linear().transpose() * m.v(t);
  for (std::size_t k = 0; k < w.people.size(); ++k) {
    const Pedestrian& p = w.people[k];
    const Eigen::Vector2d c = p.start + p.velocity * t;
    const Eigen::Vector3d v_world(p.velocity.x(), p.velocity.y(), 0.0);
    const int n = 2 + static_cast<int>(rng() % 2);
    for (int j = 0; j < n; ++j) {
      Eigen::Vector3d x_world(c.x(), c.y(), h(rng));
      const Eigen::Vector3d toward = (T_wr.translation() - x_world).normalized();
      x_world += 0.3 * Eigen::Vector3d(toward.x(), toward.y(), 0).normalized();  // front face
      Eigen::Vector3d x = T_wr.inverse() * x_world;
      const double az = std::atan2(x.y(), x.x());
      if (std::abs(az) > 75 * test::kDeg || x.x() <= 0) continue;  // outside the field of view
      x += Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1;
      const sensors::RadarPoint rp =
          test::radar_point(x, T_wr.linear().transpose() * v_world, v_radar, 0.05, rng);
      indices.push_back(static_cast<int>(scan.points.size()));
      scan.points.push_back(rp);
      cluster.push_back(static_cast<int>(k));
      speed.push_back(rp.doppler + x.normalized().dot(v_radar));
    }
  }
  return scan;
}

struct Score {
  int dyn = 0, dyn_removed = 0, stat = 0, stat_removed = 0, ground_near = 0, ground_near_removed = 0;
  double recall() const { return double(dyn_removed) / dyn; }
  double false_rate() const { return double(stat_removed) / stat; }
};

// Static detections of the scene (walls, ground) and clutter, added to the radar scan.
void add_static_and_clutter(const World& w, const test::Motion& m, double t, const Eigen::Isometry3d& T_br,
                            std::mt19937_64& rng, sensors::RadarScan& scan) {
  const Eigen::Isometry3d T_wr = test::T_world_body(m, t) * T_br;
  const Eigen::Vector3d v_radar = T_wr.linear().transpose() * m.v(t);
  std::uniform_real_distribution<double> u(-1, 1);
  int added = 0;
  while (added < 150) {
    const Eigen::Vector3d d = test::radar_direction(rng);
    const test::Hit h = test::cast(w.scene, T_wr.translation(), T_wr.linear() * d, t);
    if (!(h.range < 80.0) || h.id >= 100) continue;
    scan.points.push_back(test::radar_point(d * h.range + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1,
                                            Eigen::Vector3d::Zero(), v_radar, 0.05, rng));
    ++added;
  }
  for (int k = 0; k < 10; ++k) {
    sensors::RadarPoint p = test::radar_point(test::radar_direction(rng) * (5 + 40 * (u(rng) + 1)),
                                              Eigen::Vector3d::Zero(), v_radar, 0.0, rng);
    p.doppler = static_cast<float>(8.0 * u(rng));
    scan.points.push_back(p);
  }
}

Score run(const DynamicRemovalConfig& cfg, bool print, bool full_radar_chain = false) {
  const test::Motion m = test::line(2.0, 0.3);  // body 0.3 m above the ground, 2 m/s
  const Eigen::Isometry3d T_bl = mount(0.0, 0.4), T_br = mount(0.3, 0.3);
  const double t0 = 1.0;
  const World w = street(t0 + 0.05);
  std::mt19937_64 rng(17);
  test::ScanTruth truth;
  const sensors::LidarScan scan = test::vlp16_scan(
      w.scene, [&](double t) { return test::T_world_body(m, t) * T_bl; }, t0, 0.02, rng, &truth);
  std::vector<int> cluster, indices;
  std::vector<double> speed;
  const double t_radar = t0 + 0.06;
  sensors::RadarScan radar = radar_of(w, m, t_radar, T_br, rng, cluster, speed, indices);
  std::vector<std::uint8_t> one_call_removed;
  if (full_radar_chain) {
    // The radar pipeline finds the dynamic points itself, among static returns and clutter.
    add_static_and_clutter(w, m, t_radar, T_br, rng, radar);
    const RadarFrame f = RadarPreprocessor({}, T_br).process(radar, Eigen::Vector3d::Zero());
    EXPECT_EQ(f.ego.status, EgoVelocityStatus::kOk);
    EXPECT_LT((f.body.v_body - m.v(t_radar)).norm(), 0.05);
    int truly_dynamic = 0;
    for (int i : f.segmentation.dynamic_indices) truly_dynamic += i < static_cast<int>(indices.size());
    if (print) {
      std::printf("radar chain: %zu dynamic found, %d of them on pedestrians (of %zu)\n",
                  f.segmentation.dynamic_indices.size(), truly_dynamic, indices.size());
    }
    // The one-call LiDAR step must give the same as the steps below.
    LidarPreprocessResult pre;
    preprocess_lidar(scan, PoseTrajectory::from_imu(test::state_at(m, t0 - 0.05),
                                                    test::imu_samples(m, t0 - 0.1, t0 + 0.15, 200.0), scan.t_end),
                     &radar, &f, T_bl, T_br, cfg, pre);
    one_call_removed = pre.removal.removed;
    EXPECT_EQ(pre.filtered.size(), scan.points.size() - pre.removal.n_removed);
    EXPECT_EQ(pre.radar_dynamic.size(), f.segmentation.dynamic_indices.size());
    indices = f.segmentation.dynamic_indices;
    cluster = f.segmentation.cluster;
    speed = f.segmentation.radial_speed;
  }

  const auto imu = test::imu_samples(m, t0 - 0.1, t0 + 0.15, 200.0);
  const PoseTrajectory traj = PoseTrajectory::from_imu(test::state_at(m, t0 - 0.05), imu, scan.t_end);
  std::vector<sensors::LidarPoint> deskewed;
  deskew_scan(scan, traj, T_bl, deskewed);
  const Eigen::Isometry3d T_lr = T_lidar_radar(PoseAtTime(traj), t_radar, scan.t_end, T_br, T_bl);
  const auto aligned = align_radar_points(radar, indices, cluster, speed, T_lr,
                                          cfg.predict_radial_motion ? scan.t_end - t_radar : 0.0);
  const DynamicRemovalResult r = remove_dynamic_points(deskewed, aligned, T_bl, cfg);
  EXPECT_EQ(r.removed.size(), scan.points.size());
  if (full_radar_chain) {
    EXPECT_EQ(one_call_removed, r.removed);
  }

  Score s;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const int id = truth.id[i];
    const bool removed = r.removed[i];
    if (id >= 100) {
      if (id == 105) continue;  // behind the robot: the radar cannot see it
      ++s.dyn;
      s.dyn_removed += removed;
    } else {
      ++s.stat;
      s.stat_removed += removed;
      if (id == 0) {
        // Ground within 1 m of a pedestrian: must be restored.
        for (const Pedestrian& p : w.people) {
          const Eigen::Vector2d c = p.start + p.velocity * (t0 + 0.05);
          if ((truth.world[i].head<2>() - c).norm() < 1.0) {
            ++s.ground_near;
            s.ground_near_removed += removed;
            break;
          }
        }
      }
    }
  }
  if (print) {
    std::printf("dynamic removed %.3f (%d/%d), static removed %.4f (%d/%d), ground near people "
                "removed %d/%d, %zu restored\n",
                s.recall(), s.dyn_removed, s.dyn, s.false_rate(), s.stat_removed, s.stat,
                s.ground_near_removed, s.ground_near, r.n_ground_restored);
  }
  return s;
}

TEST(DynamicRemoval, RemovesWholePedestriansKeepsTheRest) {
  const Score s = run({}, true);
  ASSERT_GT(s.dyn, 300);
  EXPECT_GE(s.recall(), 0.9);
  EXPECT_LE(s.false_rate(), 0.02);
  EXPECT_LE(s.ground_near_removed, s.ground_near / 20);  // ground restored
}

TEST(DynamicRemoval, FullChainFromRawRadar) {
  const Score s = run({}, true, /*full_radar_chain=*/true);
  EXPECT_GE(s.recall(), 0.9);
  EXPECT_LE(s.false_rate(), 0.02);
}

TEST(DynamicRemoval, ClusterExtentIsWhatRemovesTheWholeBody) {
  DynamicRemovalConfig balls_only;
  balls_only.use_cluster_extent = false;
  const Score s = run(balls_only, true);
  EXPECT_LT(s.recall(), 0.85);  // equation (2) alone misses most of a sparsely seen pedestrian
  DynamicRemovalConfig no_restore;
  no_restore.restore_ground = false;
  const Score t = run(no_restore, true);
  EXPECT_GT(t.ground_near_removed, t.ground_near / 3);  // without restoration the ground goes too
}

TEST(DynamicRemoval, NothingToRemove) {
  std::vector<sensors::LidarPoint> pts(100);
  for (int i = 0; i < 100; ++i) pts[i].x = float(i);
  const DynamicRemovalResult r = remove_dynamic_points(pts, {}, Eigen::Isometry3d::Identity(), {});
  EXPECT_EQ(r.n_removed, 0u);
  std::vector<sensors::LidarPoint> kept;
  keep_static_points(pts, r, kept);
  EXPECT_EQ(kept.size(), 100u);
  // One radar point without a cluster: only its epsilon ball (equation 2) applies.
  DynamicRadarPoint d;
  d.p_lidar = Eigen::Vector3d(50.0, 0.0, 0.0);
  const std::vector<DynamicRadarPoint> radar = {d};
  DynamicRemovalConfig cfg;
  cfg.epsilon = 1.5;
  cfg.restore_ground = false;
  const DynamicRemovalResult r2 = remove_dynamic_points(pts, radar, Eigen::Isometry3d::Identity(), cfg);
  EXPECT_EQ(r2.n_removed, 3u);  // x = 49, 50, 51
  EXPECT_TRUE(r2.removed[49] && r2.removed[50] && r2.removed[51]);
  keep_static_points(pts, r2, kept);
  EXPECT_EQ(kept.size(), 97u);
  EXPECT_THROW(keep_static_points(std::span(pts).first(10), r2, kept), std::invalid_argument);
  // In place: the same points in the same order.
  std::vector<sensors::LidarPoint> in_place = pts;
  keep_static_points(in_place, r2);
  ASSERT_EQ(in_place.size(), kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) EXPECT_EQ(in_place[i].x, kept[i].x);
  EXPECT_EQ(in_place[49].x, 52.0f);
  in_place.pop_back();
  EXPECT_THROW(keep_static_points(in_place, r2), std::invalid_argument);
  cfg.epsilon = -1.0;
  EXPECT_THROW(remove_dynamic_points(pts, radar, Eigen::Isometry3d::Identity(), cfg), std::invalid_argument);
}

}  // namespace
}  // namespace afrlio::fusion
