// The chi-square statistic (equation 6), the classes (7), the smoothed weight (8) and the
// policies' decisions.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "fusion/gps_gate.hpp"
#include "sensors/rng.hpp"

namespace afrlio::fusion {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(ChiSquare, StatisticIsTheMahalanobisNorm) {
  Matrix6d A = Matrix6d::Zero();
  A.diagonal() << 1.0, 4.0, 0.25, 1.0, 1.0, 9.0;
  Vector6d e;
  e << 1.0, 2.0, 0.5, 0.0, 0.0, 3.0;
  EXPECT_NEAR(chi_square_statistic(e, A), 1.0 + 1.0 + 1.0 + 1.0, 1e-12);
  // Correlated: lambda = e^T A^-1 e.
  A(0, 1) = A(1, 0) = 1.5;
  EXPECT_NEAR(chi_square_statistic(e, A), e.dot(A.ldlt().solve(e)), 1e-12);
}

TEST(ChiSquare, RejectsBadInput) {
  Matrix6d A = Matrix6d::Identity();
  Vector6d e = Vector6d::Ones();
  A(3, 3) = -1.0;
  EXPECT_THROW(chi_square_statistic(e, A), std::invalid_argument);
  A = Matrix6d::Identity();
  A(0, 5) = 0.5;  // not symmetric
  EXPECT_THROW(chi_square_statistic(e, A), std::invalid_argument);
  A = Matrix6d::Identity();
  e(2) = kNaN;
  EXPECT_THROW(chi_square_statistic(e, A), std::invalid_argument);
}

// e ~ N(0, A) with a random full A: lambda follows chi2(6) (mean 6, variance 12, 95% quantile
// 12.59): the statistic whitens with A^-1, not A.
TEST(ChiSquare, FollowsChiSquareSixUnderTheNullHypothesis) {
  sensors::Rng rng(21);
  std::normal_distribution<double> n(0.0, 1.0);
  Matrix6d B;
  for (int i = 0; i < 36; ++i) B(i / 6, i % 6) = n(rng);
  const Matrix6d A = B * B.transpose() + 0.1 * Matrix6d::Identity();
  const Matrix6d L = A.llt().matrixL();
  std::vector<double> lambdas;
  for (int i = 0; i < 20000; ++i) {
    Vector6d z;
    for (int j = 0; j < 6; ++j) z(j) = n(rng);
    lambdas.push_back(chi_square_statistic(L * z, A));
  }
  double mean = 0.0;
  for (double l : lambdas) mean += l;
  mean /= static_cast<double>(lambdas.size());
  std::sort(lambdas.begin(), lambdas.end());
  EXPECT_NEAR(mean, 6.0, 0.1);
  EXPECT_NEAR(lambdas[static_cast<std::size_t>(0.95 * lambdas.size())], 12.59, 0.4);
  EXPECT_NEAR(lambdas[static_cast<std::size_t>(0.999 * lambdas.size())], 22.46, 2.0);
}

TEST(Classes, FollowEquationSeven) {
  EXPECT_EQ(classify(12.58, 12.59, 22.46), GpsClass::kNormal);
  EXPECT_EQ(classify(12.59, 12.59, 22.46), GpsClass::kUncertain);
  EXPECT_EQ(classify(22.46, 12.59, 22.46), GpsClass::kUncertain);
  EXPECT_EQ(classify(22.47, 12.59, 22.46), GpsClass::kAbnormal);
  EXPECT_EQ(classify(kNaN, 12.59, 22.46), GpsClass::kNone);
  EXPECT_STREQ(to_string(GpsClass::kUncertain), "uncertain");
  EXPECT_STREQ(to_string(GpsClass::kNone), "none");
}

TEST(Weights, InstantaneousWeightIsTheRelativeChiSquareLikelihood) {
  EXPECT_EQ(instantaneous_weight(3.0, 12.59, 22.46), 1.0);
  EXPECT_NEAR(instantaneous_weight(12.59, 12.59, 22.46), 1.0, 1e-12);
  const double l = 16.81;
  EXPECT_NEAR(instantaneous_weight(l, 12.59, 22.46),
              (l * l * std::exp(-l / 2)) / (12.59 * 12.59 * std::exp(-12.59 / 2)), 1e-12);
  EXPECT_EQ(instantaneous_weight(22.5, 12.59, 22.46), 0.0);
  double prev = 1.0;
  for (double x = 12.6; x <= 22.46; x += 0.1) {
    const double w = instantaneous_weight(x, 12.59, 22.46);
    EXPECT_LT(w, prev);
    EXPECT_GT(w, 0.0);
    prev = w;
  }
}

GateInput in(double t, double lambda, double chain = 1.0) {
  return {t, lambda, chain};
}

TEST(AdaptiveGate, RampsInWithEquationEightThenTrustsNormalFixes) {
  GateConfig c;
  GpsGate gate(GpsPolicy::kAdaptive, c);
  // The first fixes after the alignment are on probation: weight = rho, rho_n = 1 - (1-a)^n.
  double t = 0.0;
  double rho = 0.0;
  int n = 0;
  while (true) {
    const GateDecision d = gate.decide(in(t, 2.0));
    rho = c.alpha + (1.0 - c.alpha) * rho;
    ++n;
    EXPECT_EQ(d.cls, GpsClass::kNormal);
    EXPECT_NEAR(d.rho, rho, 1e-12);
    EXPECT_NEAR(d.weight, rho, 1e-12);
    if (!d.probation) {
      // This fix ended the probation: it is the new reference, the next ones weigh 1.
      EXPECT_TRUE(d.becomes_reference);
      t += 0.2;
      EXPECT_EQ(gate.decide(in(t, 2.0)).weight, 1.0);
      rho = c.alpha + (1.0 - c.alpha) * rho;
      break;
    }
    EXPECT_FALSE(d.becomes_reference);
    t += 0.2;
    ASSERT_LT(n, 100);
  }
  EXPECT_GE(rho, c.full_weight_rho);
  EXPECT_GE(t, c.probation_min_s);
  // An abnormal fix is left out and is never a reference; rho drops.
  GateDecision d = gate.decide(in(t += 0.2, 40.0));
  EXPECT_EQ(d.cls, GpsClass::kAbnormal);
  EXPECT_EQ(d.weight, 0.0);
  EXPECT_FALSE(d.becomes_reference);
  EXPECT_NEAR(d.rho, (1.0 - c.alpha) * rho, 1e-12);
  // An uncertain fix enters with the smoothed weight and is not a reference.
  const double rho_before = d.rho;
  d = gate.decide(in(t += 0.2, 15.0));
  EXPECT_EQ(d.cls, GpsClass::kUncertain);
  const double expected =
      c.alpha * instantaneous_weight(15.0, c.t_min, c.t_max) + (1.0 - c.alpha) * rho_before;
  EXPECT_NEAR(d.weight, expected, 1e-12);
  EXPECT_FALSE(d.becomes_reference);
}

TEST(AdaptiveGate, AnOutageRestartsTheRamp) {
  GateConfig c;
  GpsGate gate(GpsPolicy::kAdaptive, c);
  double t = 0.0;
  for (int i = 0; i < 50; ++i) gate.decide(in(t += 0.2, 2.0));
  EXPECT_FALSE(gate.on_probation());
  EXPECT_EQ(gate.decide(in(t += 0.2, 2.0)).weight, 1.0);
  // 30 s without fixes (a tunnel): the next normal fix enters at alpha, not at 1.
  const GateDecision d = gate.decide(in(t += 30.0, 2.0));
  EXPECT_TRUE(d.probation);
  EXPECT_NEAR(d.weight, c.alpha, 1e-12);
  EXPECT_FALSE(d.becomes_reference);
}

TEST(AdaptiveGate, AStepOnProbationIsLeftOutAndPullsTheRampDown) {
  GateConfig c;
  GpsGate gate(GpsPolicy::kAdaptive, c);
  double t = 0.0;
  gate.decide(in(t += 0.2, 2.0));
  gate.decide(in(t += 0.2, 2.0));
  const double rho = gate.rho();
  ASSERT_GT(rho, 0.2);
  // Normal against the old reference, but a 50-chi2 step from the last fix the graph took: out,
  // and its zero enters equation (8).
  GateInput step = in(t += 0.2, 2.0);
  step.lambda_step = 50.0;
  const GateDecision d = gate.decide(step);
  EXPECT_EQ(d.weight, 0.0);
  EXPECT_NEAR(d.rho, (1.0 - c.alpha) * rho, 1e-12);
  EXPECT_TRUE(d.probation);
  // The same step seen only by the chain test (the previous fix, maybe an outlier) is no step.
  const GateDecision e = gate.decide(in(t += 0.2, 2.0, 50.0));
  EXPECT_GT(e.weight, 0.0);
}

TEST(AdaptiveGate, RecoversFromAWrongReference) {
  GateConfig c;
  GpsGate gate(GpsPolicy::kAdaptive, c);
  double t = 0.0;
  for (int i = 0; i < 50; ++i) gate.decide(in(t += 0.2, 2.0));
  // The reference went bad: every fix is abnormal against it but agrees with the previous one.
  for (int i = 1; i < c.recovery_fixes; ++i) {
    EXPECT_FALSE(gate.decide(in(t += 0.2, 60.0, 3.0)).becomes_reference) << i;
  }
  const GateDecision d = gate.decide(in(t += 0.2, 60.0, 3.0));
  EXPECT_TRUE(d.becomes_reference);
  EXPECT_TRUE(d.probation);
  EXPECT_EQ(d.weight, 0.0);
  // Abnormal fixes that disagree with each other never trigger it.
  GpsGate gate2(GpsPolicy::kAdaptive, c);
  for (int i = 0; i < 50; ++i) gate2.decide(in(t += 0.2, 2.0));
  for (int i = 0; i < 3 * c.recovery_fixes; ++i) {
    EXPECT_FALSE(gate2.decide(in(t += 0.2, 60.0, 80.0)).becomes_reference);
  }
}

TEST(ThresholdGate, AcceptsAtFullWeightOrRejects) {
  GateConfig c;
  GpsGate gate(GpsPolicy::kThreshold, c);
  GateDecision d = gate.decide(in(0.0, kNaN));
  EXPECT_TRUE(d.becomes_reference);
  d = gate.decide(in(0.2, c.t_threshold - 0.01));
  EXPECT_EQ(d.cls, GpsClass::kNormal);
  EXPECT_EQ(d.weight, 1.0);
  EXPECT_TRUE(d.becomes_reference);
  d = gate.decide(in(0.4, c.t_threshold + 0.01));
  EXPECT_EQ(d.cls, GpsClass::kAbnormal);
  EXPECT_EQ(d.weight, 0.0);
  EXPECT_FALSE(d.becomes_reference);
  // No ramp after an outage: one threshold, nothing else.
  d = gate.decide(in(60.0, 1.0));
  EXPECT_EQ(d.weight, 1.0);
}

TEST(ConstantAndOffGates, IgnoreTheTest) {
  GateConfig c;
  GpsGate constant(GpsPolicy::kConstant, c);
  GateDecision d = constant.decide(in(0.0, 500.0));
  EXPECT_EQ(d.weight, 1.0);
  EXPECT_EQ(d.cls, GpsClass::kAbnormal);  // reported, not used
  EXPECT_TRUE(d.becomes_reference);
  GpsGate off(GpsPolicy::kOff, c);
  d = off.decide(in(0.0, 1.0));
  EXPECT_EQ(d.weight, 0.0);
  EXPECT_EQ(d.cls, GpsClass::kNone);
}

TEST(Policies, ParseAndPrint) {
  for (auto p :
       {GpsPolicy::kOff, GpsPolicy::kConstant, GpsPolicy::kThreshold, GpsPolicy::kAdaptive}) {
    EXPECT_EQ(parse_gps_policy(to_string(p)), p);
  }
  EXPECT_THROW(parse_gps_policy("sometimes"), std::invalid_argument);
  GateConfig bad;
  bad.alpha = 1.0;
  EXPECT_THROW(GpsGate(GpsPolicy::kAdaptive, bad), std::invalid_argument);
}

}  // namespace
}  // namespace afrlio::fusion
