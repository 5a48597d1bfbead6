// The Ceres factors of the pose graph: residual values, autodiff Jacobians against central
// differences on the manifold, and optimisation recovering a known truth.
#include <cmath>
#include <random>
#include <vector>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "fusion/factors/between_factor.hpp"
#include "fusion/alignment_statistics.hpp"
#include "fusion/factors/alignment_prior_factor.hpp"
#include "fusion/factors/gps_enu_factor.hpp"
#include "fusion/factors/pose_prior_factor.hpp"
#include "fusion/pose_graph.hpp"
#include "sensors/rng.hpp"

namespace afrlio::fusion {
namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  return a < 1e-15 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Eigen::Isometry3d random_pose(sensors::Rng& rng, double t_scale) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = exp_so3(Eigen::Vector3d(n(rng), n(rng), n(rng)));
  T.translation() = t_scale * Eigen::Vector3d(n(rng), n(rng), n(rng));
  return T;
}

Matrix6d random_spd6(sensors::Rng& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Matrix6d B;
  for (int i = 0; i < 36; ++i) B(i / 6, i % 6) = n(rng);
  return B * B.transpose() * 0.01 + Matrix6d::Identity() * 1e-3;
}

// A parameter block: ambient values and whether it lives on the quaternion manifold.
struct Block {
  std::vector<double> x;
  bool quaternion = false;
};

Vec evaluate(const ceres::CostFunction& f, std::vector<Block>& blocks,
             std::vector<Mat>* J_ambient) {
  std::vector<const double*> params;
  for (auto& b : blocks) params.push_back(b.x.data());
  Vec r(f.num_residuals());
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J;
  std::vector<double*> J_ptr;
  if (J_ambient) {
    for (auto& b : blocks) {
      J.emplace_back(f.num_residuals(), static_cast<int>(b.x.size()));
      J_ptr.push_back(J.back().data());
    }
  }
  EXPECT_TRUE(f.Evaluate(params.data(), r.data(), J_ambient ? J_ptr.data() : nullptr));
  if (J_ambient) {
    J_ambient->clear();
    for (auto& j : J) J_ambient->push_back(j);
  }
  return r;
}

// Analytic (autodiff) Jacobians in the tangent space vs central differences of r(x [+] delta).
void check_jacobians(const ceres::CostFunction& f, std::vector<Block> blocks) {
  const ceres::EigenQuaternionManifold manifold;
  std::vector<Mat> J_ambient;
  evaluate(f, blocks, &J_ambient);
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const int tangent = blocks[k].quaternion ? 3 : static_cast<int>(blocks[k].x.size());
    Mat J_analytic = J_ambient[k];
    if (blocks[k].quaternion) {
      Eigen::Matrix<double, 4, 3, Eigen::RowMajor> P;
      manifold.PlusJacobian(blocks[k].x.data(), P.data());
      J_analytic = J_ambient[k] * P;
    }
    const double h = 1e-6;
    Mat J_numeric(f.num_residuals(), tangent);
    for (int i = 0; i < tangent; ++i) {
      auto perturbed = [&](double step) {
        std::vector<Block> b = blocks;
        Eigen::VectorXd delta = Eigen::VectorXd::Zero(tangent);
        delta(i) = step;
        if (blocks[k].quaternion) {
          manifold.Plus(blocks[k].x.data(), delta.data(), b[k].x.data());
        } else {
          for (int j = 0; j < tangent; ++j) b[k].x[static_cast<std::size_t>(j)] += delta(j);
        }
        return evaluate(f, b, nullptr);
      };
      J_numeric.col(i) = (perturbed(h) - perturbed(-h)) / (2.0 * h);
    }
    const double scale = 1.0 + J_numeric.cwiseAbs().maxCoeff();
    EXPECT_LT((J_analytic - J_numeric).cwiseAbs().maxCoeff(), 1e-6 * scale)
        << "block " << k << "\nanalytic\n"
        << J_analytic << "\nnumeric\n"
        << J_numeric;
  }
}

Block quat_block(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return {{q.x(), q.y(), q.z(), q.w()}, true};
}
Block trans_block(const Eigen::Isometry3d& T) {
  return {{T.translation().x(), T.translation().y(), T.translation().z()}, false};
}

TEST(BetweenFactor, JacobiansMatchNumericalOnTheManifold) {
  sensors::Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d Ta = random_pose(rng, 5.0), Tb = random_pose(rng, 5.0);
    const Eigen::Isometry3d Tab = random_pose(rng, 2.0);  // a measurement far from the estimate
    const Matrix6d U = sqrt_information(random_spd6(rng), "test covariance");
    std::unique_ptr<ceres::CostFunction> f(
        factors::BetweenFactor::Create(Eigen::Quaterniond(Tab.linear()), Tab.translation(), U));
    check_jacobians(*f, {quat_block(Ta), trans_block(Ta), quat_block(Tb), trans_block(Tb)});
  }
}

TEST(BetweenFactor, ResidualIsTheWeightedRightPerturbation) {
  sensors::Rng rng(12);
  const Eigen::Isometry3d Ta = random_pose(rng, 5.0);
  const Eigen::Isometry3d Tab = random_pose(rng, 2.0);
  const Matrix6d U = sqrt_information(random_spd6(rng), "test covariance");
  std::unique_ptr<ceres::CostFunction> f(
      factors::BetweenFactor::Create(Eigen::Quaterniond(Tab.linear()), Tab.translation(), U));
  // Exact measurement: zero residual.
  std::vector<Block> blocks = {quat_block(Ta), trans_block(Ta), quat_block(Ta * Tab),
                               trans_block(Ta * Tab)};
  EXPECT_LT(evaluate(*f, blocks, nullptr).norm(), 1e-12);
  // T_b = T_a T_ab (R Exp(dtheta), t + R dp): residual = U [dtheta; dp] to first order.
  Eigen::Matrix<double, 6, 1> xi;
  xi << 2e-4, -1e-4, 3e-4, 0.01, -0.02, 0.005;
  Eigen::Isometry3d Tab_true = Tab;
  Tab_true.linear() = Tab.linear() * exp_so3(xi.head<3>());
  Tab_true.translation() = Tab.translation() + Tab.linear() * xi.tail<3>();
  blocks[2] = quat_block(Ta * Tab_true);
  blocks[3] = trans_block(Ta * Tab_true);
  const Vec r = evaluate(*f, blocks, nullptr);
  const Vec expected = U * xi;
  EXPECT_LT((r - expected).norm(), 1e-6 * (1.0 + expected.norm()));
}

TEST(GpsEnuFactor, JacobiansMatchNumericalOnTheManifold) {
  sensors::Rng rng(13);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d Tk = random_pose(rng, 20.0);
    const Eigen::Vector3d p_point(n(rng), n(rng), n(rng));
    const Eigen::Vector3d z = Tk * p_point + Eigen::Vector3d(n(rng), n(rng), n(rng));
    std::unique_ptr<ceres::CostFunction> f(
        factors::GpsEnuFactor::Create(p_point, z, 0.5, 1.0, 0.3 + 0.7 * (trial % 2)));
    Block alignment{{0.5 * n(rng), 10.0 * n(rng), 10.0 * n(rng), n(rng)}, false};
    check_jacobians(*f, {quat_block(Tk), trans_block(Tk), alignment});
  }
}

TEST(GpsEnuFactor, ResidualIsWeightedWhitenedPositionErrorInEnu) {
  const Eigen::Isometry3d Tk =
      Eigen::Translation3d(1.0, 2.0, 3.0) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d p_point(0.0, 0.0, 0.8);
  // Antenna at (1, 2, 3.8) in world; the alignment turns world by 90 deg and shifts it by
  // (10, 0, 1): ENU (8, 1, 4.8). The fix says (7.5, 1, 4.8): error (0.5, 0, 0).
  const Eigen::Vector3d z(7.5, 1.0, 4.8);
  for (double w : {1.0, 0.25}) {
    std::unique_ptr<ceres::CostFunction> f(factors::GpsEnuFactor::Create(p_point, z, 0.5, 1.0, w));
    std::vector<Block> blocks = {quat_block(Tk), trans_block(Tk),
                                 Block{{M_PI / 2.0, 10.0, 0.0, 1.0}, false}};
    const Vec r = evaluate(*f, blocks, nullptr);
    // sqrt(w) * (0.5 / 0.5) on east: the weight multiplies the squared residual (equation 9).
    EXPECT_NEAR(r(0), std::sqrt(w), 1e-12);
    EXPECT_NEAR(r(1), 0.0, 1e-12);
    EXPECT_NEAR(r(2), 0.0, 1e-12);
  }
}

// The folded factor of old fixes has exactly the cost of keeping each fix as its own factor on the
// alignment (the poses fixed), up to a constant, for any alignment: compare cost differences.
TEST(AlignmentStatistics, FoldedCostEqualsTheSumOfTheFixesCosts) {
  sensors::Rng rng(21);
  std::normal_distribution<double> n(0.0, 1.0);
  AlignmentStatistics stats;
  struct Fix {
    Eigen::Vector3d a, b;
    double sh, sv, w;
  };
  std::vector<Fix> fixes;
  for (int i = 0; i < 40; ++i) {
    Fix f{Eigen::Vector3d(30.0 * n(rng), 30.0 * n(rng), n(rng)), Eigen::Vector3d::Zero(),
          0.3 + 0.5 * std::abs(n(rng)), 0.8 + std::abs(n(rng)), 0.1 + 0.9 * (i % 3) / 2.0};
    const double psi = 0.4;
    f.b = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) * f.a + Eigen::Vector3d(5, -3, 2) +
          Eigen::Vector3d(f.sh * n(rng), f.sh * n(rng), f.sv * n(rng));
    stats.add(f.a, f.b, f.w / (f.sh * f.sh), f.w / (f.sv * f.sv));
    fixes.push_back(f);
  }
  auto direct = [&](const double* x) {
    double c = 0.0;
    for (const Fix& f : fixes) {
      std::unique_ptr<ceres::CostFunction> g(
          factors::GpsEnuFactor::Create(f.a, f.b, f.sh, f.sv, f.w));
      std::vector<Block> blocks = {Block{{0, 0, 0, 1}, true}, Block{{0, 0, 0}, false},
                                   Block{{x[0], x[1], x[2], x[3]}, false}};
      c += evaluate(*g, blocks, nullptr).squaredNorm();
    }
    return c;
  };
  auto folded = [&](const double* x) {
    double r[4];
    stats.residual(x, r);
    return r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
  };
  const double x0[4] = {0.4, 5.0, -3.0, 2.0};
  for (int trial = 0; trial < 20; ++trial) {
    const double x[4] = {0.4 + 1.5 * n(rng), 5.0 + 10.0 * n(rng), -3.0 + 10.0 * n(rng),
                         2.0 + n(rng)};
    const double d_direct = direct(x) - direct(x0), d_folded = folded(x) - folded(x0);
    EXPECT_NEAR(d_folded, d_direct, 1e-8 * (1.0 + std::abs(d_direct))) << trial;
  }
  // And its Jacobian (autodiff) against central differences.
  std::unique_ptr<ceres::CostFunction> f(factors::AlignmentPriorFactor::Create(stats));
  check_jacobians(*f, {Block{{0.9, 1.0, 2.0, 3.0}, false}});
}

TEST(SqrtInformation, WhitensAndRejectsBadCovariances) {
  sensors::Rng rng(14);
  const Matrix6d S = random_spd6(rng);
  const Matrix6d U = sqrt_information(S, "S");
  EXPECT_LT((U.transpose() * U - S.inverse()).cwiseAbs().maxCoeff(), 1e-8 * S.inverse().norm());
  Matrix6d bad = S;
  bad(0, 0) = -1.0;
  EXPECT_THROW(sqrt_information(bad, "bad"), std::invalid_argument);
  bad = S;
  bad(0, 1) += 1.0;  // not symmetric
  EXPECT_THROW(sqrt_information(bad, "bad"), std::invalid_argument);
  bad = S;
  bad(2, 2) = std::nan("");
  EXPECT_THROW(sqrt_information(bad, "bad"), std::invalid_argument);
}

// Noise-free odometry and GPS on a perturbed start: the optimiser recovers the truth.
TEST(PoseGraph, RecoversTruthFromPerturbedInitialValues) {
  sensors::Rng rng(15);
  std::normal_distribution<double> n(0.0, 1.0);
  GraphConfig gc;
  gc.window = 100;
  gc.max_iterations = 50;
  PoseGraph graph(gc);
  std::vector<Eigen::Isometry3d> truth;
  truth.push_back(Eigen::Isometry3d::Identity());
  for (int i = 1; i < 30; ++i) {
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = exp_so3(Eigen::Vector3d(0.01 * n(rng), 0.01 * n(rng), 0.1 * n(rng)));
    step.translation() = Eigen::Vector3d(1.0, 0.1 * n(rng), 0.02 * n(rng));
    truth.push_back(truth.back() * step);
  }
  const Matrix6d Sigma =
      Eigen::Matrix<double, 6, 1>(1e-6, 1e-6, 1e-6, 1e-4, 1e-4, 1e-4).asDiagonal();
  graph.add_first_keyframe(truth[0]);
  for (std::size_t i = 1; i < truth.size(); ++i) {
    Eigen::Isometry3d init = truth[i];
    init.linear() =
        init.linear() * exp_so3(Eigen::Vector3d(0.05 * n(rng), 0.05 * n(rng), 0.05 * n(rng)));
    init.translation() += Eigen::Vector3d(0.5 * n(rng), 0.5 * n(rng), 0.5 * n(rng));
    graph.add_keyframe(init, truth[i - 1].inverse() * truth[i], Sigma);
  }
  // ENU is world turned by 0.3 rad and shifted; the alignment starts 0.05 rad and 2 m off.
  Eigen::Isometry3d T_enu_world = Eigen::Isometry3d::Identity();
  T_enu_world.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_enu_world.translation() = Eigen::Vector3d(100.0, -50.0, 3.0);
  Eigen::Isometry3d T_init = T_enu_world;
  T_init.linear() = Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_init.translation() += Eigen::Vector3d(2.0, -1.0, 0.5);
  graph.set_alignment(T_init);
  const Eigen::Vector3d lever(0.0, 0.0, 0.8);
  for (std::size_t i = 2; i < truth.size(); i += 2) {
    graph.add_gps_factor(static_cast<int>(i), lever, T_enu_world * (truth[i] * lever), 0.5, 0.5,
                         1.0);
  }
  const GraphSolveSummary s = graph.optimize();
  EXPECT_GT(s.initial_cost, 1.0);
  EXPECT_LT(s.final_cost, 1e-12);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Eigen::Isometry3d E = truth[i].inverse() * graph.pose(static_cast<int>(i));
    EXPECT_LT(E.translation().norm(), 1e-5) << i;
    EXPECT_LT(Eigen::AngleAxisd(E.linear()).angle(), 1e-6) << i;
  }
  EXPECT_LT((graph.T_enu_world().matrix() - T_enu_world.matrix()).cwiseAbs().maxCoeff(), 1e-6);
}

// Drifting odometry, unbiased GPS: the graph pulls the newest pose back towards the truth, and a
// weight below 1 pulls less (equation 9).
TEST(PoseGraph, WeightScalesThePullOfAFix) {
  auto solve_with_weight = [](double w) {
    GraphConfig gc;
    gc.window = 50;
    gc.max_iterations = 20;
    PoseGraph graph(gc);
    graph.add_first_keyframe(Eigen::Isometry3d::Identity());
    const Matrix6d Sigma =
        Eigen::Matrix<double, 6, 1>(1e-6, 1e-6, 1e-6, 0.01, 0.01, 0.01).asDiagonal();
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int i = 1; i <= 20; ++i) {
      T = T * step;
      graph.add_keyframe(T, step, Sigma);
    }
    // The fix says the newest pose is 2 m to the left of the odometry. The alignment is known
    // here: the old fixes that pin it are folded factors (no free poses left for them).
    graph.set_alignment(Eigen::Isometry3d::Identity());
    for (int i = 0; i < 5; ++i) {  // keyframe 0 is the gauge: these fixes pin only the alignment
      graph.add_gps_factor(0, Eigen::Vector3d(10.0 * (i % 2), 10.0 * (i / 2), 0.0),
                           Eigen::Vector3d(10.0 * (i % 2), 10.0 * (i / 2), 0.0), 1e-3, 1e-3, 1.0);
    }
    graph.add_gps_factor(20, Eigen::Vector3d::Zero(), T.translation() + Eigen::Vector3d(0, 2, 0),
                         0.1, 0.1, w);
    graph.optimize();
    return graph.pose(20).translation().y();
  };
  const double full = solve_with_weight(1.0);
  const double tenth = solve_with_weight(0.1);
  // Odometry variance 20 * 0.01 = 0.2 m^2 at the end, fix 0.01 m^2: pull 0.2/0.21 of 2 m.
  EXPECT_NEAR(full, 2.0 * 0.2 / 0.21, 0.02);
  EXPECT_NEAR(tenth, 2.0 * 0.2 / (0.2 + 0.1), 0.03);
}

TEST(PosePriorFactor, JacobiansAndResidualAreTheWeightedRightPerturbation) {
  sensors::Rng rng(13);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Isometry3d T_mean = random_pose(rng, 5.0), T = random_pose(rng, 5.0);
    const Matrix6d U = sqrt_information(random_spd6(rng), "test covariance");
    std::unique_ptr<ceres::CostFunction> f(factors::PosePriorFactor::Create(
        Eigen::Quaterniond(T_mean.linear()), T_mean.translation(), U));
    check_jacobians(*f, {quat_block(T), trans_block(T)});
  }
  const Eigen::Isometry3d T_mean = random_pose(rng, 5.0);
  const Matrix6d U = sqrt_information(random_spd6(rng), "test covariance");
  std::unique_ptr<ceres::CostFunction> f(factors::PosePriorFactor::Create(
      Eigen::Quaterniond(T_mean.linear()), T_mean.translation(), U));
  std::vector<Block> at_mean = {quat_block(T_mean), trans_block(T_mean)};
  EXPECT_LT(evaluate(*f, at_mean, nullptr).norm(), 1e-12);
  Eigen::Matrix<double, 6, 1> xi;
  xi << -1e-4, 3e-4, 2e-4, 0.02, 0.01, -0.03;
  Eigen::Isometry3d T = T_mean;
  T.linear() = T_mean.linear() * exp_so3(xi.head<3>());
  T.translation() = T_mean.translation() + T_mean.linear() * xi.tail<3>();
  std::vector<Block> perturbed = {quat_block(T), trans_block(T)};
  const Vec expected = U * xi;
  EXPECT_LT((evaluate(*f, perturbed, nullptr) - expected).norm(), 1e-6 * (1.0 + expected.norm()));
}

}  // namespace
}  // namespace afrlio::fusion
