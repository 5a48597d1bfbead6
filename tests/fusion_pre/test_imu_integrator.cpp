// Nominal IMU propagation and timed poses: exact for constant body inputs (a circle at constant
// speed and turn rate), close for a general smooth motion, consistent interpolation, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "fusion/imu_integrator.hpp"
#include "motions.hpp"

namespace afrlio::fusion {
namespace {

using test::circle;
using test::imu_samples;
using test::kG;
using test::Motion;
using test::state_at;
using test::wobble;

double rot_error(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

TEST(ImuIntegrator, ExactOnConstantBodyInputs) {
  const Motion m = circle(5.0, 2.0);
  const auto samples = imu_samples(m, 0.0, 2.0, 200.0);
  const ImuState x = propagate(state_at(m, 0.0), samples, 2.0);
  EXPECT_LT((x.p_world_body - m.p(2.0)).norm(), 1e-9);
  EXPECT_LT((x.v_world - m.v(2.0)).norm(), 1e-9);
  EXPECT_LT(rot_error(x.R_world_body, m.R(2.0)), 1e-10);
  // One big step equals many small ones (the discretisation composes exactly).
  const ImuState one = propagate(state_at(m, 0.0), samples[0].gyro, samples[0].accel, 2.0);
  EXPECT_LT((one.p_world_body - x.p_world_body).norm(), 1e-8);
}

TEST(ImuIntegrator, CloseOnAGeneralMotionWithBiases) {
  const Motion m = wobble();
  const Eigen::Vector3d b_g(0.01, -0.02, 0.005), b_a(0.1, 0.05, -0.08);
  const auto samples = imu_samples(m, 0.0, 1.0, 200.0, b_g, b_a);
  ImuState x0 = state_at(m, 0.0);
  x0.b_g = b_g;
  x0.b_a = b_a;
  std::vector<ImuPose> poses;
  const ImuState x = propagate(x0, samples, 1.0, &poses);
  EXPECT_LT((x.p_world_body - m.p(1.0)).norm(), 2e-4);
  EXPECT_LT(rot_error(x.R_world_body, m.R(1.0)), 1e-4);
  // Poses: one at the start, one per sample inside, one at the end.
  ASSERT_EQ(poses.size(), 201u);
  EXPECT_EQ(poses.front().t, 0.0);
  EXPECT_EQ(poses.back().t, 1.0);
  // Ignoring the biases is visibly wrong (the test can fail).
  const ImuState wrong = propagate(state_at(m, 0.0), samples, 1.0);
  EXPECT_GT((wrong.p_world_body - m.p(1.0)).norm(), 0.02);
}

TEST(ImuIntegrator, TrajectoryInterpolationIsTheIntegration) {
  const Motion m = wobble();
  const auto samples = imu_samples(m, 0.0, 0.2, 200.0);
  const ImuState x0 = state_at(m, 0.0);
  const PoseTrajectory traj = PoseTrajectory::from_imu(x0, samples, 0.2);
  for (double t : {0.0, 0.0031, 0.005, 0.0123, 0.1, 0.19999, 0.2}) {
    // Propagating straight to t gives the pose the trajectory reports at t.
    const ImuState xt = propagate(x0, samples, t);
    const Eigen::Isometry3d T = traj.T_world_body(t);
    EXPECT_LT((T.translation() - xt.p_world_body).norm(), 1e-12) << t;
    EXPECT_LT(rot_error(T.linear(), xt.R_world_body), 1e-12) << t;
    EXPECT_LT((T.translation() - m.p(t)).norm(), 1e-5) << t;
  }
  // Extrapolation within the allowed margin is continuous with the last interval.
  EXPECT_LT((traj.T_world_body(0.21).translation() - m.p(0.21)).norm(), 1e-3);
  EXPECT_THROW(traj.T_world_body(0.5), std::invalid_argument);
  EXPECT_THROW(traj.T_world_body(-0.5), std::invalid_argument);
}

TEST(ImuIntegrator, SampleStampsDecideTheIntervals) {
  // Sample k covers (t_{k-1}, t_k]: a rate step at a stamp must act only after it.
  std::vector<sensors::ImuSample> s(2);
  s[0].t = 0.01;
  s[0].accel = -kG;
  s[1].t = 0.02;
  s[1].accel = -kG;
  s[1].gyro = Eigen::Vector3d(0, 0, 1.0);
  const ImuState a = propagate(ImuState{}, s, 0.01);
  EXPECT_LT(rot_error(a.R_world_body, Eigen::Matrix3d::Identity()), 1e-15);
  const ImuState b = propagate(ImuState{}, s, 0.02);
  EXPECT_NEAR(rot_error(b.R_world_body, Eigen::Matrix3d::Identity()), 0.01, 1e-12);
  // Duplicate stamps and a start exactly on a stamp are handled.
  s.insert(s.begin() + 1, s[0]);
  ImuState x;
  x.t = 0.01;
  const PoseTrajectory traj = PoseTrajectory::from_imu(x, s, 0.03);
  EXPECT_EQ(traj.poses().front().t, 0.01);
  EXPECT_NEAR(rot_error(traj.T_world_body(0.03).linear(), Eigen::Matrix3d::Identity()), 0.02, 1e-12);
}

TEST(ImuIntegrator, Exponential) {
  for (const Eigen::Vector3d& phi : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1e-9, 0, 0),
                                     Eigen::Vector3d(0.03, -0.02, 0.05), Eigen::Vector3d(0.5, 1.0, -2.0)}) {
    const Eigen::Matrix3d want = phi.norm() > 0 ? Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix()
                                                : Eigen::Matrix3d::Identity();
    EXPECT_LT((so3_exp(phi) - want).norm(), 1e-14);
    const Eigen::Vector3d x(0.3, -1.0, 2.0), f(1.0, 2.0, -0.5);
    EXPECT_LT((so3_exp_apply(phi, x) - want * x).norm(), 1e-14);
    // G2(phi) f = integral_0^1 integral_0^s Exp(phi r) f dr ds, by quadrature.
    Eigen::Vector3d g2 = Eigen::Vector3d::Zero();
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
      const double r = (i + 0.5) / n;
      g2 += (1.0 - r) * (so3_exp(phi * r) * f) / n;
    }
    EXPECT_LT((gamma2_apply(phi, f) - g2).norm(), 1e-6);
    EXPECT_LT((exp_gamma2_apply(phi, x, 0.7, f) - (want * x + 0.7 * gamma2_apply(phi, f))).norm(), 1e-14);
  }
}

TEST(ImuIntegrator, BadInputThrows) {
  std::vector<sensors::ImuSample> s(2);
  s[0].t = 0.02;
  s[1].t = 0.01;
  EXPECT_THROW(propagate(ImuState{}, s, 0.02), std::invalid_argument);  // unsorted
  s[1].t = 0.03;
  ImuState late;
  late.t = 1.0;
  EXPECT_THROW(propagate(late, s, 0.5), std::invalid_argument);  // t_end before the state
  EXPECT_THROW(propagate(ImuState{}, std::span<const sensors::ImuSample>{}, 0.1), std::invalid_argument);
  s[0].gyro.x() = NAN;
  EXPECT_THROW(propagate(ImuState{}, s, 0.02), std::invalid_argument);
  EXPECT_THROW(propagate(ImuState{}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), -1.0),
               std::invalid_argument);
  EXPECT_THROW(PoseTrajectory(std::vector<ImuPose>{}), std::invalid_argument);
  std::vector<ImuPose> same(2);
  EXPECT_THROW(PoseTrajectory(std::move(same)), std::invalid_argument);  // times not increasing
}

}  // namespace
}  // namespace afrlio::fusion
