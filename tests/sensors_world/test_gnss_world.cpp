// The GNSS model in the real simulated world (issue 4): no fix inside a real tunnel; silent
// outliers (error beyond 3 reported sigma, nominal covariance) concentrated near the portals and
// their tall buildings rather than under the open sky.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/sensors_world/world_run.hpp"

namespace {

using namespace afrlio;
using worldtest::record;

struct Tally {
  int inside = 0, inside_fix = 0;
  int near = 0, near_fix = 0, near_outliers = 0;
  int open = 0, open_fix = 0, open_outliers = 0;
  double max_sigma_ratio = 0.0;
};

// tunnel_gnss.yaml: tunnel x = 150..550 m; 24 m buildings beside both portals (x = 115..145 and
// 555..585); lower buildings at x = 25..55 and 680..720. "Near": within about 50 m of a portal;
// "open sky": the start (x < 10) and x > 620 away from the portal buildings.
void run(std::uint64_t seed, Tally& t) {
  const auto rec = record("tunnel_gnss.yaml", seed, 75.0, {false, false, false, true});
  const auto& cfg = rec.sim.scenario.sensors.gps;
  for (const auto& g : rec.gnss) {
    const double x = (g.body.T_world_body() * rec.rig.T_body_antenna).translation().x();
    if (g.fix.fix)
      t.max_sigma_ratio = std::max({t.max_sigma_ratio, g.fix.sigma_h / cfg.horizontal_sigma,
                                    g.fix.sigma_v / cfg.vertical_sigma});
    if (x > 160.0 && x < 540.0) {
      ++t.inside;
      t.inside_fix += g.fix.fix;
    } else if ((x > 100.0 && x <= 160.0) || (x >= 540.0 && x < 610.0)) {
      ++t.near;
      t.near_fix += g.fix.fix;
      t.near_outliers += g.fix.fix && g.truth.outlier;
    } else if (x < 10.0 || x > 620.0) {
      ++t.open;
      t.open_fix += g.fix.fix;
      t.open_outliers += g.fix.fix && g.truth.outlier;
    }
  }
}

TEST(GnssWorld, NoFixInTheTunnelOutliersAtThePortals) {
  // Eight seeds: the open-sky errors are time-correlated (Gauss-Markov atmosphere), so one run's
  // ~90 open-sky epochs are only a few independent samples; pooled they are enough.
  Tally t;
  for (std::uint64_t seed = 15; seed < 23; ++seed) {
    Tally one;
    run(seed, one);
    std::printf("tunnel_gnss seed %d: inside %d epochs, %d fixes; near portals %d fixes, %d "
                "outliers; open sky %d fixes, %d outliers\n",
                static_cast<int>(seed), one.inside, one.inside_fix, one.near_fix,
                one.near_outliers, one.open_fix, one.open_outliers);
    EXPECT_GE(one.inside, 100);  // 390 m at 12 m/s, 5 Hz: about 160 epochs
    EXPECT_EQ(one.inside_fix, 0) << "seed " << seed;
    t.inside += one.inside;
    t.near += one.near;
    t.near_fix += one.near_fix;
    t.near_outliers += one.near_outliers;
    t.open += one.open;
    t.open_fix += one.open_fix;
    t.open_outliers += one.open_outliers;
    t.max_sigma_ratio = std::max(t.max_sigma_ratio, one.max_sigma_ratio);
  }
  const double near_rate = static_cast<double>(t.near_outliers) / std::max(t.near_fix, 1);
  const double open_rate = static_cast<double>(t.open_outliers) / std::max(t.open_fix, 1);
  std::printf("tunnel_gnss seeds 15-22 pooled: near portals %d fixes of %d epochs, outliers "
              "%.1f%%; open sky %d fixes of %d epochs, outliers %.1f%%; max reported/nominal "
              "sigma %.3f\n",
              t.near_fix, t.near, 100.0 * near_rate, t.open_fix, t.open, 100.0 * open_rate,
              t.max_sigma_ratio);
  // Open sky: a fix every epoch and about the Gaussian 3-sigma rate (horizontal 1.1%, vertical
  // 0.3%; blocked satellites near the low buildings add some): at most 6% of ~700 fixes.
  EXPECT_GE(t.open_fix, t.open - 8);
  EXPECT_LE(open_rate, 0.06);
  // Near the portals and their tall buildings most fixes are outliers, and silent: the reported
  // covariance is the nominal one everywhere.
  ASSERT_GE(t.near_fix, 200);
  EXPECT_GE(near_rate, 0.5);
  EXPECT_GT(near_rate, 5.0 * open_rate);
  EXPECT_NEAR(t.max_sigma_ratio, 1.0, 1e-9);
}

}  // namespace
