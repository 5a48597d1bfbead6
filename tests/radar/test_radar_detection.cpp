// Radar detection statistics, false alarms, multipath ghosts, noise against SNR, smoke,
// determinism and typical point counts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <span>
#include <stdexcept>

#include "sensors/radar_model.hpp"
#include "tests/lidar/mock_world.hpp"

namespace afrlio {
namespace {

using sensors::RadarConfig;
using sensors::RadarLabel;
using sensors::RadarModel;

constexpr double kDeg = std::numbers::pi / 180.0;

RadarConfig quiet() {
  RadarConfig c;
  c.false_alarms = 0.0;
  return c;
}

// Each beam meets a surface square to it at range R + 0.3 k, k = (azimuth cell + 2 elevation
// cell) mod 4: angular neighbours always fall in other range cells, so the angle estimator's
// peak picking never merges them and every beam is an independent detection trial.
class CheckerCaster : public sensors::RayCaster {
 public:
  double range = 100.0;
  sensors::Material material;
  static int k_of(const Eigen::Vector3d& d) {
    const int a = static_cast<int>(std::floor((std::atan2(d.y(), d.x()) / kDeg + 75.0) / 1.0));
    const int e = static_cast<int>(std::floor((std::asin(d.z()) / kDeg + 15.0) / 2.0));
    return (a + 2 * e) % 4;
  }
  void cast(std::span<const sensors::Ray> rays, std::span<sensors::RayHit> hits) const override {
    for (std::size_t i = 0; i < rays.size(); ++i) {
      sensors::RayHit& h = hits[i];
      h = {};
      h.hit = true;
      h.range = range + 0.3 * k_of(rays[i].direction);
      h.point = rays[i].origin + h.range * rays[i].direction;
      h.normal = -rays[i].direction;
      h.material = material;
      h.body_id = 1;
    }
  }
};

// Mean SNR, independently of the model: C sigma / R^4 with C = 10^1.3 * 200^4 / 10 (a 10 m^2
// target at 13 dB at max_range) and sigma = rcs_per_m2 * R^2 daz del at normal incidence. The
// detected fraction of the beams must follow Swerling I, P_D = P_FA^(1 / (1 + SNR)).
TEST(RadarDetection, DetectionProbabilityFollowsSwerlingOne) {
  for (double range : {80.0, 120.0, 150.0, 180.0}) {
    CheckerCaster world;
    world.range = range;
    world.material.rcs_per_m2 = 0.1f;
    test::ClosedFormMotion still;
    sensors::Rng rng(10);
    RadarModel model(quiet(), rng);
    const double p_fa = 0.01 / (800.0 * 150.0 * 15.0);  // false_alarms 0: the 0.01 floor
    ASSERT_NEAR(model.link().false_alarm_probability() / p_fa, 1.0, 1e-12);
    double expected = 0.0, snr_db = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double r = range + 0.3 * k;
      const double sigma = 0.1 * r * r * (1.0 * kDeg) * (2.0 * kDeg);
      const double snr = std::pow(10.0, 1.3) * std::pow(200.0, 4) / 10.0 * sigma / std::pow(r, 4);
      expected += 0.25 * std::pow(p_fa, 1.0 / (1.0 + snr));
      snr_db += 0.25 * 10.0 * std::log10(snr);
    }
    const int frames = 10;
    double detected = 0.0;
    for (int frame = 0; frame < frames; ++frame)
      detected += model.scan(0.1 * frame, still, Eigen::Isometry3d::Identity(), world).points.size();
    const double beams = static_cast<double>(frames * model.beams());
    const double tol = 4.0 * std::sqrt(expected * (1 - expected) / beams) + 1e-3;
    EXPECT_NEAR(detected / beams, expected, tol) << "range " << range;
    std::printf("surface at %.0f m, SNR %.1f dB: detected %.3f of the beams, Swerling I %.3f\n",
                range, snr_db, detected / beams, expected);
  }
}

TEST(RadarDetection, FalseAlarmsArePoissonAndUniform) {
  test::MockWorld empty;
  test::ClosedFormMotion still;
  sensors::Rng rng(11);
  RadarConfig cfg;  // 10 false alarms per frame by default
  RadarModel model(cfg, rng);
  const int frames = 400;
  double sum = 0.0, sum2 = 0.0, range_sum = 0.0, az_sum = 0.0;
  int total = 0;
  for (int f = 0; f < frames; ++f) {
    sensors::RadarScanTruth truth;
    const auto scan = model.scan(0.1 * f, still, Eigen::Isometry3d::Identity(), empty, &truth);
    const double n = static_cast<double>(scan.points.size());
    sum += n;
    sum2 += n * n;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const auto& p = scan.points[i];
      EXPECT_EQ(truth.points[i].label, RadarLabel::kFalseAlarm);
      EXPECT_EQ(truth.points[i].doppler_true, 0.f);
      EXPECT_EQ(truth.points[i].body, -1);
      const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
      const double az = std::atan2(p.y, p.x);
      EXPECT_LT(std::abs(az), 75.5 * kDeg);
      EXPECT_GT(p.snr, 10.0 * std::log10(model.link().threshold() - 1.0) - 1e-3);
      range_sum += r;
      az_sum += az;
      ++total;
    }
  }
  const double mean = sum / frames, var = sum2 / frames - mean * mean;
  EXPECT_NEAR(mean, 10.0, 4.0 * std::sqrt(10.0 / frames));
  // Poisson: variance = mean (the variance estimate's sd is about sqrt(2 / frames) * mean).
  EXPECT_NEAR(var, 10.0, 4.0 * std::sqrt(2.0 / frames) * 10.0);
  // Uniform over the range cells and the azimuth field of view.
  EXPECT_NEAR(range_sum / total, 0.5 * (0.5 + 200.0), 4.0 * (199.5 / std::sqrt(12.0)) / std::sqrt(total));
  EXPECT_NEAR(az_sum / total, 0.0, 4.0 * (150.0 * kDeg / std::sqrt(12.0)) / std::sqrt(total));
}

// A specular wall y = 5 beside the radar and a target at (25, 1): beams that hit the wall and
// bounce onto the target see its mirror image about the wall, at (25, 9): behind the wall.
TEST(RadarMultipath, GhostAppearsBehindASpecularWall) {
  sensors::Material wall;
  wall.specular = true;
  wall.rcs_per_m2 = 0.05f;
  sensors::Material metal;
  metal.rcs_per_m2 = 10.0f;
  auto make_world = [&](bool specular) {
    test::MockWorld w;
    sensors::Material m = wall;
    m.specular = specular;
    w.surfaces.push_back(test::plane(Eigen::Vector3d(0, 5, 0), Eigen::Vector3d::UnitY(), m, 1));
    test::MockSurface target = test::box(Eigen::Vector3d(24, 0, -1), Eigen::Vector3d(26, 2, 1.5), metal, 9);
    target.dynamic = true;
    target.velocity = Eigen::Vector3d(0.0, 1.5, 0.0);  // moving towards the wall
    w.surfaces.push_back(target);
    return w;
  };
  test::ClosedFormMotion motion;
  motion.v = Eigen::Vector3d(2.0, 0.0, 0.0);
  sensors::Rng rng(12);
  RadarModel model(quiet(), rng);
  int ghosts = 0, direct = 0;
  double ghost_snr = 0.0, direct_snr = 0.0;
  const test::MockWorld world = make_world(true);
  for (int f = 0; f < 20; ++f) {
    const double t = 0.01 * f;
    sensors::RadarScanTruth truth;
    const auto scan = model.scan(t, motion, Eigen::Isometry3d::Identity(), world, &truth);
    const Eigen::Vector3d p_radar = motion.at(t).p_world_body;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      const auto& p = scan.points[i];
      const Eigen::Vector3d q = p_radar + Eigen::Vector3d(p.x, p.y, p.z);  // world (no rotation)
      if (truth.points[i].label == RadarLabel::kGhost) {
        ++ghosts;
        ghost_snr += p.snr;
        EXPECT_EQ(truth.points[i].body, 9);
        EXPECT_GT(q.y(), 5.0);  // behind the wall
        // Near the mirror image of the target (box y 0..2 mirrored: 8..10), x 24..26.
        EXPECT_NEAR(q.x(), 25.0, 2.5);
        EXPECT_NEAR(q.y(), 9.0, 2.5);
        // The image moves with the mirrored velocity (0, -1.5, 0): Doppler along the beam.
        const Eigen::Vector3d u = Eigen::Vector3d(p.x, p.y, p.z).normalized();
        const double expected = (Eigen::Vector3d(0, -1.5, 0) - motion.v).dot(u);
        EXPECT_NEAR(truth.points[i].doppler_true, expected, 0.1);
      } else if (truth.points[i].body == 9) {
        ++direct;
        direct_snr += p.snr;
      }
    }
  }
  ASSERT_GT(ghosts, 20);
  ASSERT_GT(direct, 20);
  // A few dB weaker than the direct returns (two Fresnel bounces, 12 dB at this 70 deg incidence, plus 2 dB, and a longer path).
  EXPECT_LT(ghost_snr / ghosts, direct_snr / direct - 3.0);
  std::printf("ghosts %.1f per frame at %.1f dB mean SNR; direct %.1f per frame at %.1f dB\n",
              ghosts / 20.0, ghost_snr / ghosts, direct / 20.0, direct_snr / direct);

  // The same wall without the specular flag makes no ghost.
  const test::MockWorld matte = make_world(false);
  sensors::RadarScanTruth truth;
  model.scan(0.0, motion, Eigen::Isometry3d::Identity(), matte, &truth);
  for (const auto& t : truth.points) EXPECT_NE(t.label, RadarLabel::kGhost);
}

// Noise grows as SNR falls: range residuals against a sphere around the radar, near and far,
// normalised by the model's sigma(SNR), have unit RMS.
TEST(RadarDetection, NoiseGrowsAsSnrFalls) {
  double mean_sigma[2] = {0.0, 0.0};
  const double ranges[2] = {20.0, 170.0};
  for (int k = 0; k < 2; ++k) {
    test::MockWorld world;
    world.surfaces.push_back(test::sphere(Eigen::Vector3d::Zero(), ranges[k]));
    test::ClosedFormMotion still;
    sensors::Rng rng(13);
    RadarModel model(quiet(), rng);
    double z2 = 0.0, sigma_sum = 0.0;
    int n = 0;
    for (int f = 0; f < 5; ++f) {
      for (const auto& p : model.scan(0.1 * f, still, Eigen::Isometry3d::Identity(), world).points) {
        const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
        const double sigma = model.link().range_sigma(std::pow(10.0, p.snr / 10.0));
        z2 += std::pow((r - ranges[k]) / sigma, 2);
        sigma_sum += sigma;
        ++n;
      }
    }
    ASSERT_GT(n, 1000);
    EXPECT_NEAR(std::sqrt(z2 / n), 1.0, 4.0 / std::sqrt(2.0 * n) + 0.01) << "range " << ranges[k];
    mean_sigma[k] = sigma_sum / n;
    std::printf("sphere at %.0f m: mean range sigma %.4f m over %d points\n", ranges[k], mean_sigma[k], n);
  }
  EXPECT_GT(mean_sigma[1], 1.3 * mean_sigma[0]);
  sensors::Rng rng(1);
  RadarModel model(quiet(), rng);
  EXPECT_GT(model.link().range_sigma(10.0), 2.0 * model.link().range_sigma(1000.0));
  EXPECT_GT(model.link().azimuth_sigma(10.0), 1.5 * model.link().azimuth_sigma(1000.0));
  EXPECT_NEAR(model.link().doppler_sigma(1e9), 0.05, 1e-6);  // config doppler_noise at high SNR
}

// The CA-CFAR: flat ground seen at grazing angles spreads over many range cells and raises its
// own threshold, so only the steep beams near the radar detect it; with no clutter in the
// training cells (a huge training window) the same ground is detected much farther out.
TEST(RadarDetection, CfarSuppressesGrazingClutter) {
  test::MockWorld world;
  sensors::Material asphalt;
  asphalt.rcs_per_m2 = 0.05f;
  world.surfaces.push_back(test::plane(Eigen::Vector3d(0, 0, -0.6), Eigen::Vector3d::UnitZ(), asphalt));
  test::ClosedFormMotion motion;
  motion.v = Eigen::Vector3d(3.0, 0.0, 0.0);
  auto farthest = [&](const sensors::RadarLinkBudget& budget, double* count) {
    sensors::Rng rng(15);
    RadarModel model(quiet(), rng, budget);
    double far = 0.0;
    *count = 0.0;
    for (int f = 0; f < 10; ++f) {
      for (const auto& p : model.scan(0.1 * f, motion, Eigen::Isometry3d::Identity(), world).points) {
        far = std::max(far, static_cast<double>(std::hypot(p.x, p.y)));
        *count += 0.1;
      }
    }
    return far;
  };
  double with_cfar = 0.0, without = 0.0;
  sensors::RadarLinkBudget no_clutter_in_training;
  no_clutter_in_training.cfar_training_cells = 1e12;
  const double far_cfar = farthest(sensors::RadarLinkBudget{}, &with_cfar);
  const double far_plain = farthest(no_clutter_in_training, &without);
  std::printf("ground: %.0f points per frame out to %.1f m with the CFAR, %.0f out to %.1f m without\n",
              with_cfar, far_cfar, without, far_plain);
  EXPECT_LT(far_cfar, 6.0);
  EXPECT_GT(far_plain, 1.5 * far_cfar);
  EXPECT_GT(without, 1.3 * with_cfar);
}

// A street: ground, building fronts on both sides, parked cars, a pedestrian.
test::MockWorld street() {
  test::MockWorld w;
  sensors::Material asphalt;
  asphalt.rcs_per_m2 = 0.05f;
  asphalt.reflectivity = 0.2f;
  w.surfaces.push_back(test::plane(Eigen::Vector3d(0, 0, -0.6), Eigen::Vector3d::UnitZ(), asphalt, 1));
  sensors::Material facade;
  w.surfaces.push_back(test::box(Eigen::Vector3d(-50, 9, -0.6), Eigen::Vector3d(150, 20, 15), facade, 2));
  w.surfaces.push_back(test::box(Eigen::Vector3d(-50, -20, -0.6), Eigen::Vector3d(150, -8, 12), facade, 3));
  sensors::Material car;
  car.rcs_per_m2 = 3.0f;
  for (int k = 0; k < 6; ++k) {
    const double x = 8.0 + 14.0 * k;
    w.surfaces.push_back(test::box(Eigen::Vector3d(x, 5, -0.6), Eigen::Vector3d(x + 4.5, 6.8, 0.9), car, 10 + k));
  }
  test::MockSurface person = test::box(Eigen::Vector3d(20, -2, -0.6), Eigen::Vector3d(20.5, -1.4, 1.2), {}, 30);
  person.dynamic = true;
  person.velocity = Eigen::Vector3d(0.0, 1.2, 0.0);
  w.surfaces.push_back(person);
  return w;
}

TEST(RadarDetection, AStreetGivesAFewHundredPointsPerFrame) {
  const test::MockWorld world = street();
  test::ClosedFormMotion motion;
  motion.v = Eigen::Vector3d(5.0, 0.0, 0.0);
  sensors::Rng rng(14);
  RadarModel model(RadarConfig{}, rng);
  double total = 0.0, fa = 0.0, dyn = 0.0, ground = 0.0;
  const int frames = 20;
  for (int f = 0; f < frames; ++f) {
    sensors::RadarScanTruth truth;
    const auto scan = model.scan(0.1 * f, motion, Eigen::Isometry3d::Identity(), world, &truth);
    total += scan.points.size();
    for (const auto& t : truth.points) {
      fa += t.label == RadarLabel::kFalseAlarm;
      dyn += t.label == RadarLabel::kDynamic;
      ground += t.body == 1;
    }
  }
  std::printf("street: %.0f points per frame (%zu beams): %.1f false alarms, %.1f on the pedestrian, "
              "%.0f on the ground\n", total / frames, model.beams(), fa / frames, dyn / frames, ground / frames);
  EXPECT_GT(total / frames, 150.0);
  EXPECT_LT(total / frames, 1200.0);
  EXPECT_NEAR(fa / frames, 10.0, 4.0 * std::sqrt(10.0 / frames));
  EXPECT_GT(dyn / frames, 2.0);
}

TEST(RadarDetection, SmokeHasNoEffectAndSameSeedSameBits) {
  test::MockWorld clear = street();
  test::MockWorld smoky = street();
  smoky.smoke.push_back({Eigen::Vector3d(-10, -10, -2), Eigen::Vector3d(40, 10, 5), 2.0});
  test::ClosedFormMotion motion;
  motion.v = Eigen::Vector3d(2.0, 0.1, 0.0);
  auto run = [&motion](const test::MockWorld& w, std::uint64_t seed) {
    sensors::Rng rng = sensors::make_rng(seed, sensors::RngStream::kRadar);
    RadarModel model(RadarConfig{}, rng);
    sensors::RadarScan all;
    for (int f = 0; f < 3; ++f) {
      const auto s = model.scan(0.1 * f, motion, Eigen::Isometry3d::Identity(), w);
      all.points.insert(all.points.end(), s.points.begin(), s.points.end());
    }
    return all;
  };
  const auto a = run(clear, 5), b = run(smoky, 5), c = run(clear, 6);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(a.points[0])), 0);
  EXPECT_FALSE(a.points.size() == c.points.size() &&
               std::memcmp(a.points.data(), c.points.data(), a.points.size() * sizeof(a.points[0])) == 0);
}

TEST(RadarDetection, BadConfigThrows) {
  sensors::Rng rng(1);
  auto make = [&rng](RadarConfig c) { RadarModel m(c, rng); };
  RadarConfig c;
  c.rate = -1.0;
  EXPECT_THROW(make(c), std::invalid_argument);
  c = {};
  c.azimuth_fov_deg = 0.0;
  EXPECT_THROW(make(c), std::invalid_argument);
  c = {};
  c.range_resolution = 0.0;
  EXPECT_THROW(make(c), std::invalid_argument);
  c = {};
  c.azimuth_resolution_deg = 0.0001;  // 1.5 M beams
  EXPECT_THROW(make(c), std::invalid_argument);
  c = {};
  c.false_alarms = -1.0;
  EXPECT_THROW(make(c), std::invalid_argument);
  c = {};
  c.doppler_noise = std::nan("");
  EXPECT_THROW(make(c), std::invalid_argument);
}

}  // namespace
}  // namespace afrlio
