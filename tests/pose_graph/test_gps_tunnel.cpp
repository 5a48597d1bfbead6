// The synthetic tunnel of issue 7, in the spirit of the paper's URBAN_B0: a straight drive at
// 10 m/s, 1200 m, a 300 m tunnel (x = 400..700 m) without any fix, silent multipath bursts of
// 5-20 m for 2-3 s just before the entry portal and just after the exit portal (nominal sigma
// reported). The odometry drifts exactly as its reported covariance says: 0.3 mrad and 2 cm per
// metre outside, three times that in the tunnel (where the front end runs radar-inertial: about
// 0.9 % of the distance, the upper end of anchors.md's 0.3-1 %). GNSS sigma 0.5 m horizontal.
// Ten fixed seeds; every policy sees the same data.
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "drive_runner.hpp"

namespace afrlio::test {
namespace {

DriveConfig tunnel_drive() {
  DriveConfig dc;
  dc.sigma_rot_yaw = 3e-4;
  dc.sigma_trans = 0.02;
  dc.tunnel_noise_scale = 3.0;
  return dc;
}

fusion::BackendConfig config_for(fusion::GpsPolicy policy, const DriveConfig& dc) {
  fusion::BackendConfig c;
  c.policy = policy;
  c.p_body_antenna = dc.p_body_antenna;
  return c;
}

struct PolicyTotals {
  double ape_sum = 0.0;
  double worst_jump = 0.0;
  int seeds = 0;
  double mean_ape() const { return ape_sum / seeds; }
};

TEST(GpsTunnel, AdaptiveRejectsThePortalMultipathAndComesBackSmoothly) {
  const DriveConfig dc = tunnel_drive();
  const std::vector<fusion::GpsPolicy> policies = {
      fusion::GpsPolicy::kOff, fusion::GpsPolicy::kConstant, fusion::GpsPolicy::kThreshold,
      fusion::GpsPolicy::kAdaptive};
  std::vector<PolicyTotals> totals(policies.size());
  const double jump_bound = 3.0 * dc.sigma_h;  // 3 sigma of the reported horizontal fix noise
  std::printf("seed  policy     APE[m]  recall  accept  exit-jump[m]\n");
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Drive d = make_drive(dc, seed);
    std::vector<double> ape(policies.size());
    for (std::size_t p = 0; p < policies.size(); ++p) {
      const RunResult r = run_drive(d, config_for(policies[p], dc));
      const GateScore s = score_gate(r);
      const double jump = max_jump(r, d.t_tunnel_out, d.t_tunnel_out + 10.0);
      std::printf("%4lu  %-9s  %6.3f  %6.3f  %6.3f  %6.3f\n", static_cast<unsigned long>(seed),
                  fusion::to_string(policies[p]), r.ape_rmse, s.recall(), s.acceptance(), jump);
      totals[p].ape_sum += r.ape_rmse;
      totals[p].worst_jump = std::max(totals[p].worst_jump, jump);
      ++totals[p].seeds;
      ape[p] = r.ape_rmse;
      if (policies[p] == fusion::GpsPolicy::kAdaptive) {
        EXPECT_GE(s.recall(), 0.95) << "seed " << seed;
        EXPECT_GE(s.acceptance(), 0.9) << "seed " << seed;
        EXPECT_LE(jump, jump_bound) << "seed " << seed;
      }
    }
    // Adaptive is never worse than threshold by more than its slower ramp after the exit costs
    // (up to 6 % measured).
    EXPECT_LE(ape[3], 1.1 * ape[2]) << "seed " << seed;
  }
  for (std::size_t p = 0; p < policies.size(); ++p) {
    std::printf("mean  %-9s  APE %.3f m, worst exit jump %.3f m\n", fusion::to_string(policies[p]),
                totals[p].mean_ape(), totals[p].worst_jump);
  }
  const double off = totals[0].mean_ape(), constant = totals[1].mean_ape();
  const double threshold = totals[2].mean_ape(), adaptive = totals[3].mean_ape();
  std::printf("adaptive / threshold = %.3f, adaptive / constant = %.3f\n", adaptive / threshold,
              adaptive / constant);
  EXPECT_GT(constant, 2.0 * off);         // constant: visibly corrupted by the outliers
  EXPECT_LE(adaptive, 0.2 * constant);    // the gate
  // Threshold locks out on some seeds. Both improved when the test took the graph's estimate of the
  // reference (threshold 1.45 -> 1.00 m, adaptive 0.96 -> 0.82 m): the ratio went 0.66 -> 0.82.
  EXPECT_LE(adaptive, 0.85 * threshold);
  EXPECT_GT(totals[1].worst_jump, 3.0 * jump_bound);  // constant jumps to the biased fixes
}

}  // namespace
}  // namespace afrlio::test
