// The deskew integrator (fusion/imu_integrator.hpp) and the IESKF's propagation
// (fusion/imu_propagation.hpp) must move the nominal state identically: the poses a scan is
// deskewed with are the poses the filter predicts.
#include <gtest/gtest.h>

#include <random>

#include "fusion/imu_integrator.hpp"
#include "fusion/imu_propagation.hpp"

namespace afrlio::fusion {
namespace {

TEST(ImuConsistency, SameNominalPropagationAsTheFilter) {
  std::mt19937_64 rng(77);
  std::normal_distribution<double> n(0.0, 1.0);
  auto vec = [&](double s) -> Eigen::Vector3d { return Eigen::Vector3d(n(rng), n(rng), n(rng)) * s; };
  for (int trial = 0; trial < 200; ++trial) {
    NavState f;
    f.R_world_body = so3_exp(vec(1.0));
    f.p_world_body = vec(10.0);
    f.v_world_body = vec(3.0);
    f.b_gyro = vec(0.01);
    f.b_accel = vec(0.1);
    f.g_world = Eigen::Vector3d(0, 0, -9.81) + vec(0.05);
    ImuState x;
    x.R_world_body = f.R_world_body;
    x.p_world_body = f.p_world_body;
    x.v_world = f.v_world_body;
    x.b_g = f.b_gyro;
    x.b_a = f.b_accel;
    x.g_world = f.g_world;
    const Eigen::Vector3d gyro = vec(trial % 3 == 0 ? 1e-4 : 1.0), accel = vec(5.0);
    const double dt = trial % 2 ? 0.005 : 0.1;
    const NavState f1 = propagate_state(f, gyro, accel, dt);
    const ImuState x1 = propagate(x, gyro, accel, dt);
    EXPECT_LT((f1.R_world_body - x1.R_world_body).norm(), 1e-12);
    EXPECT_LT((f1.p_world_body - x1.p_world_body).norm(), 1e-10);
    EXPECT_LT((f1.v_world_body - x1.v_world).norm(), 1e-10);
  }
}

}  // namespace
}  // namespace afrlio::fusion
