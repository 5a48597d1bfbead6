// LiDAR in smoke: two-way Beer-Lambert attenuation against the detection threshold, the smoke's
// own backscatter peak and strongest-return logic, against independent oracles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "sensors/lidar_echo.hpp"
#include "sensors/vlp16_model.hpp"
#include "tests/lidar/mock_world.hpp"

namespace afrlio {
namespace {

using sensors::LidarConfig;
using sensors::LidarLinkBudget;
using sensors::LidarEchoModel;
using sensors::RayHit;
using sensors::Vlp16Model;

// Brute-force P_soft(R) = int w(R - r) beta xi T^2 / r^2 dr with a 2 mm step, straight from the
// formula in lidar_echo.hpp (independent of the model's cell integrals and peak search).
sensors::SmokeEcho oracle_peak(const RayHit& hit, double scale, double backscatter,
                               const LidarLinkBudget& b, double limit) {
  const double dr = 0.002, L = b.pulse_length;
  limit = std::min(limit, 45.0);  // every case below peaks well within 45 m
  auto clipped = [&](double r) { return r <= limit; };  // the segments end at the hit
  auto alpha = [&](double r) {
    double a = 0.0;
    for (int k = 0; k < hit.smoke_count; ++k)
      if (r >= hit.smoke[k].r_in && r <= hit.smoke[k].r_out && clipped(r)) a += hit.smoke[k].extinction;
    return a * scale;
  };
  auto xi = [&](double r) {
    return std::clamp((r - b.overlap_start) / (b.overlap_full - b.overlap_start), 0.0, 1.0);
  };
  const int n = static_cast<int>((limit + 0.5 * L) / dr);
  std::vector<double> g(n), tau(n + 1, 0.0);
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * dr;
    tau[i + 1] = tau[i] + alpha(r) * dr;
    const double t2 = std::exp(-(tau[i] + tau[i + 1]));  // exp(-2 tau(r)) at the midpoint
    g[i] = backscatter * alpha(r) / std::numbers::pi * xi(r) * t2 / (r * r) * dr;
  }
  sensors::SmokeEcho best;
  const int taps = static_cast<int>(L / dr);
  for (int j = 0; j < n; j += 10) {
    const double R = (j + 0.5) * dr;
    double p = 0.0;
    for (int m = 0; m < taps && j - m >= 0; ++m) {
      const double s = std::sin(std::numbers::pi * (m * dr) / L);
      p += s * s * g[j - m];
    }
    if (p > best.power) best = {p, R - 0.5 * L, R};
  }
  return best;
}

RayHit smoky_hit(std::initializer_list<sensors::SmokeSegment> segments, double range, bool hit) {
  RayHit h;
  h.hit = hit;
  h.range = range;
  for (const auto& s : segments) {
    h.smoke[h.smoke_count++] = s;
    h.optical_depth += s.extinction * (s.r_out - s.r_in);
  }
  return h;
}

TEST(LidarEcho, BackscatterPeakMatchesTheBruteForceIntegral) {
  const LidarLinkBudget b;
  const double scale = 0.5, k = 0.003;
  const LidarEchoModel model(b, 100.0, scale, k);
  struct Case {
    RayHit hit;
    const char* name;
  };
  const Case cases[] = {
      {smoky_hit({{0.f, 100.f, 0.06f}}, 100.0, false), "light uniform"},
      {smoky_hit({{0.f, 100.f, 0.4f}}, 100.0, false), "dense uniform"},
      {smoky_hit({{0.f, 100.f, 1.2f}}, 100.0, false), "very dense uniform"},
      {smoky_hit({{0.f, 30.f, 0.2f}}, 30.0, true), "uniform up to a wall"},
      {smoky_hit({{12.f, 25.f, 0.8f}}, 40.0, true), "cloud ahead"},
      {smoky_hit({{0.f, 8.f, 0.05f}, {8.f, 20.f, 2.0f}}, 20.0, true), "thin then dense"},
      {smoky_hit({{0.f, 3.f, 0.3f}}, 3.0, true), "wall inside the pulse"},
  };
  for (const Case& c : cases) {
    const sensors::SmokeEcho e = model.smoke_echo(c.hit, 100.0);
    const sensors::SmokeEcho o = oracle_peak(c.hit, scale, k, b, c.hit.hit ? c.hit.range : 100.0);
    EXPECT_NEAR(e.power / o.power, 1.0, 0.02) << c.name;
    EXPECT_NEAR(e.range, o.range, 0.12) << c.name;
  }
  // Hahner et al.: the fog's backscatter peaks about 4.6 m from the sensor (on the pulse's
  // leading-edge axis; reported L/2 = 3 m nearer, where hard targets sit at their true range).
  const sensors::SmokeEcho light = model.smoke_echo(cases[0].hit, 100.0);
  EXPECT_GT(light.pulse_peak, 4.3);
  EXPECT_LT(light.pulse_peak, 5.0);
  EXPECT_NEAR(light.range, light.pulse_peak - 0.5 * b.pulse_length, 1e-12);
  // No smoke, no echo; no backscatter coefficient, no echo.
  EXPECT_EQ(model.smoke_echo(smoky_hit({}, 50.0, true), 100.0).power, 0.0);
  EXPECT_EQ(LidarEchoModel(b, 100.0, scale, 0.0).smoke_echo(cases[1].hit, 100.0).power, 0.0);
}

// The sensor inside uniform smoke goes through an interpolated table of the exact integral.
TEST(LidarEcho, UniformSmokeTableMatchesTheExactIntegral) {
  const LidarEchoModel model(LidarLinkBudget{}, 100.0, 0.5, 0.003);
  for (double alpha = 2e-4; alpha < 9.5; alpha *= 1.37) {
    const double r_in = alpha < 1.0 ? 0.4 : 0.0;
    const RayHit h = smoky_hit({{static_cast<float>(r_in), 100.f, static_cast<float>(alpha / 0.5)}}, 100.0, false);
    const sensors::SmokeEcho table = model.smoke_echo(h, 100.0);
    sensors::SmokeEcho exact = model.uniform_echo_exact(alpha);
    exact.power *= std::exp(2.0 * alpha * r_in);
    EXPECT_NEAR(table.power / exact.power, 1.0, 0.005) << "alpha " << alpha;
    EXPECT_NEAR(table.pulse_peak, exact.pulse_peak, 0.02) << "alpha " << alpha;
  }
}

TEST(LidarEcho, ThresholdIsTheReferenceTargetAtMaxRange) {
  const LidarEchoModel model(LidarLinkBudget{}, 100.0, 0.5, 0.003);
  const double rho_ref = LidarLinkBudget{}.reference_reflectivity;
  EXPECT_DOUBLE_EQ(model.threshold(), model.hard_power(rho_ref, 1.0, 0.0, 100.0));
  EXPECT_NEAR(model.threshold(), rho_ref / std::numbers::pi / 1e4, 1e-15);
  // Two-way Beer-Lambert at 905 nm: exp(-2 * 0.5 * tau_visible).
  EXPECT_NEAR(model.hard_power(0.5, 1.0, 2.0, 10.0) / model.hard_power(0.5, 1.0, 0.0, 10.0),
              std::exp(-2.0), 1e-12);
}

// Everything at one range R on a sphere of reflectivity rho, in uniform smoke, backscatter off:
// the fraction of firings that return is Phi(margin_dB / sigma_dB), margin the link budget's.
TEST(LidarSmoke, ReturnFractionFollowsTheLinkBudget) {
  const double R = 30.0, rho = 0.5, scale = 0.5;
  for (double alpha_visible : {0.0, 0.05, 0.1, 0.125, 0.135, 0.15}) {
    test::MockWorld world;
    sensors::Material m;
    m.reflectivity = static_cast<float>(rho);
    world.surfaces.push_back(test::sphere(Eigen::Vector3d::Zero(), R, m));
    world.smoke.push_back({Eigen::Vector3d::Constant(-50), Eigen::Vector3d::Constant(50), alpha_visible});
    test::ClosedFormMotion still;
    sensors::Rng rng(42);
    LidarConfig cfg;
    cfg.smoke_backscatter = 0.0;
    Vlp16Model model(cfg, rng);
    const auto scan = model.scan(0.0, still, Eigen::Isometry3d::Identity(), world);
    const double n = static_cast<double>(model.rays_per_scan());
    const double fraction = scan.points.size() / n;
    // Independent link budget: P / P_min = (rho / rho_ref) (100 / R)^2 exp(-2 scale alpha R).
    const double rho_ref = LidarLinkBudget{}.reference_reflectivity;
    const double margin_db =
        10.0 * std::log10(rho / rho_ref * std::pow(100.0 / R, 2) * std::exp(-2.0 * scale * alpha_visible * R));
    const double expected = 0.5 * std::erfc(-margin_db / 1.0 / std::sqrt(2.0));
    const double tol = 4.0 * std::sqrt(std::max(expected * (1.0 - expected), 1.0 / n) / n) + 1e-3;
    EXPECT_NEAR(fraction, expected, tol) << "alpha " << alpha_visible << " margin " << margin_db << " dB";
  }
}

struct SmokeScene {
  test::MockWorld world;
  test::ClosedFormMotion still;
  sensors::LidarScanTruth truth;
  sensors::LidarScan scan;
  std::size_t rays = 0;
  void run(double alpha905, double wall_radius, std::uint64_t seed = 5) {
    world.surfaces.push_back(test::sphere(Eigen::Vector3d::Zero(), wall_radius));
    world.smoke.push_back({Eigen::Vector3d::Constant(-150), Eigen::Vector3d::Constant(150), alpha905 / 0.5});
    sensors::Rng rng(seed);
    Vlp16Model model(LidarConfig{}, rng);
    scan = model.scan(0.0, still, Eigen::Isometry3d::Identity(), world, &truth);
    rays = model.rays_per_scan();
  }
  std::size_t count(sensors::LidarLabel label) const {
    std::size_t n = 0;
    for (const auto& t : truth.points) n += t.label == label;
    return n;
  }
};

TEST(LidarSmoke, DenseSmokeMakesAShellOfNearReturns) {
  SmokeScene s;
  s.run(0.2, 30.0);  // alpha_905 = 0.2 1/m (MOR 15 m), walls at 30 m: far beyond the 11 m fade
  const std::size_t smoke = s.count(sensors::LidarLabel::kSmoke);
  EXPECT_GT(smoke, 0.95 * s.rays);
  EXPECT_EQ(s.count(sensors::LidarLabel::kStatic), 0u);
  for (std::size_t i = 0; i < s.scan.points.size(); ++i) {
    if (s.truth.points[i].label != sensors::LidarLabel::kSmoke) continue;
    EXPECT_EQ(s.truth.points[i].body, -1);
    EXPECT_GT(s.truth.points[i].range_true, 1.2f);  // a shell 1.5 m out
    EXPECT_LT(s.truth.points[i].range_true, 1.8f);
    EXPECT_LT(s.scan.points[i].intensity, 3.0f);  // smoke returns are faint
  }
}

TEST(LidarSmoke, LightSmokeOnlyAttenuates) {
  SmokeScene s;
  s.run(0.01, 30.0);  // MOR 300 m: the backscatter stays 5 dB under the threshold
  EXPECT_EQ(s.count(sensors::LidarLabel::kSmoke), 0u);
  EXPECT_EQ(s.count(sensors::LidarLabel::kStatic), s.rays);
}

TEST(LidarSmoke, NearTargetsBeatTheBackscatter) {
  SmokeScene s;
  s.run(0.2, 6.0);  // strongest return: the wall at 6 m is far stronger than the smoke
  EXPECT_EQ(s.count(sensors::LidarLabel::kStatic), s.rays);
}

// A dense cloud 3 m ahead returns from its front; the wall behind it is gone. (An optically thick
// cloud at range R returns about smoke_backscatter / (2 pi R^2): with the calibrated 0.0006 it
// stays under the threshold beyond about 5.5 m, the limit of this calibration.)
TEST(LidarSmoke, ACloudAheadReturnsFromItsFront) {
  test::MockWorld world;
  world.surfaces.push_back(test::plane(Eigen::Vector3d(40, 0, 0), Eigen::Vector3d::UnitX()));
  world.smoke.push_back({Eigen::Vector3d(3, -40, -20), Eigen::Vector3d(25, 40, 20), 2.0});
  test::ClosedFormMotion still;
  sensors::Rng rng(8);
  Vlp16Model model(LidarConfig{}, rng);
  sensors::LidarScanTruth truth;
  const auto scan = model.scan(0.0, still, Eigen::Isometry3d::Identity(), world, &truth);
  int smoke = 0, wall = 0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const auto& p = scan.points[i];
    if (truth.points[i].label == sensors::LidarLabel::kSmoke) {
      ++smoke;
      EXPECT_GT(p.x, 2.85f);  // at the cloud's front, not nearer
      EXPECT_LT(p.x, 4.0f);
    } else {
      ++wall;
    }
  }
  EXPECT_GT(smoke, 1000);
  EXPECT_EQ(wall, 0);  // optical depth 22 through the cloud
}

// Hahner et al. (anchors.md): range beyond which a target's return becomes a fog point,
// alpha 0.03: 65 m, 0.06: 36 m, 0.1: 24 m, 0.2: 14 m. Ours, for a reflectivity-0.5 target at
// normal incidence: the radius at which half the firings no longer return the target, and the
// share of smoke points among the firings 25 % beyond it. Printed for the report.
TEST(LidarSmoke, CrossoverRangesAgainstHahner) {
  const double alphas[] = {0.03, 0.06, 0.1, 0.2};
  const double hahner[] = {65.0, 36.0, 24.0, 14.0};
  double previous = 1e9;
  for (int k = 0; k < 4; ++k) {
    double lo = 2.0, hi = 100.0;
    for (int it = 0; it < 14; ++it) {
      const double mid = 0.5 * (lo + hi);
      SmokeScene s;
      s.run(alphas[k], mid, 100 + it);
      const double kept = static_cast<double>(s.count(sensors::LidarLabel::kStatic)) / s.rays;
      (kept > 0.5 ? lo : hi) = mid;
    }
    const double crossover = 0.5 * (lo + hi);
    SmokeScene beyond;
    beyond.run(alphas[k], 1.25 * crossover);
    const double smoke_share = static_cast<double>(beyond.count(sensors::LidarLabel::kSmoke)) / beyond.rays;
    const double mor = std::log(20.0) / alphas[k];
    std::printf("alpha_905 %.2f: target lost beyond %.1f m (Hahner %.0f m, ratio %.2f; %.2f MOR); "
                "smoke points at 1.25x: %.0f %%\n",
                alphas[k], crossover, hahner[k], crossover / hahner[k], crossover / mor,
                100.0 * smoke_share);
    EXPECT_LT(crossover, previous);
    EXPECT_GT(crossover / hahner[k], 0.45);
    EXPECT_LT(crossover / hahner[k], 1.1);
    if (alphas[k] >= 0.06) {
      EXPECT_GT(smoke_share, 0.5) << "alpha " << alphas[k];
    }
    previous = crossover;
  }
}

}  // namespace
}  // namespace afrlio
