// The LiDAR update restricted to its well-conditioned subspace (fusion/well_conditioned_model.hpp):
// a synthetic tunnel of plane rows (normals across the x axis, plus a few near-axial ones that
// carry a biased x) must move the filter laterally and vertically as the full update does and
// leave x and its variance untouched; a well-conditioned set of rows passes through unchanged.
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "fusion/ieskf.hpp"
#include "fusion/well_conditioned_model.hpp"
#include "sensors/rng.hpp"

namespace afrlio::fusion {
namespace {

// Plane rows r = n^T (p - p_target) + bias, pose Jacobian [0 n^T], unit variance.
class PlaneRows : public MeasurementModel {
 public:
  struct Row {
    Eigen::Vector3d normal;
    double bias = 0.0;
  };
  PlaneRows(std::vector<Row> rows, const Eigen::Vector3d& p_target) : rows_(std::move(rows)), p_target_(p_target) {}
  void linearize(const NavState& x, int /*iteration*/, NormalEquations& eq) override {
    for (const Row& row : rows_) {
      Eigen::Matrix<double, 1, 6> J = Eigen::Matrix<double, 1, 6>::Zero();
      J.tail<3>() = row.normal.transpose();
      eq.add_pose_row(row.normal.dot(x.p_world_body - p_target_) + row.bias, J, 1.0 / (0.05 * 0.05));
    }
  }

 private:
  std::vector<Row> rows_;
  Eigen::Vector3d p_target_;
};

// A tunnel along x: walls (normals +-y) and floor / ceiling (+-z), slightly tilted by noise, plus
// a few near-axial rows (1% of them) that put the position 0.5 m ahead along x.
std::vector<PlaneRows::Row> tunnel_rows(sensors::Rng& rng) {
  std::normal_distribution<double> tilt(0.0, 0.02);
  std::vector<PlaneRows::Row> rows;
  for (int i = 0; i < 400; ++i) {
    const double sign = (i % 2 == 0) ? 1.0 : -1.0;
    Eigen::Vector3d n = sign * ((i % 4 < 2) ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ());
    n += Eigen::Vector3d(tilt(rng), tilt(rng), tilt(rng));
    rows.push_back({n.normalized(), 0.0});
  }
  for (int i = 0; i < 4; ++i) rows.push_back({Eigen::Vector3d(1.0, 0.3, 0.0).normalized(), -0.5});
  return rows;
}

Ieskf filter_at(const Eigen::Vector3d& p) {
  NavState x;
  x.p_world_body = p;
  return Ieskf(x, StateMatrix::Identity() * 0.25);
}

TEST(DegenerateTranslationDirections, FindsTheTunnelAxisOnly) {
  sensors::Rng rng(3);
  PlaneRows model(tunnel_rows(rng), Eigen::Vector3d::Zero());
  NormalEquations eq;
  model.linearize(NavState{}, 0, eq);
  const DegenerateDirections d = degenerate_translation_directions(eq.information().topLeftCorner<6, 6>(), 0.01);
  ASSERT_EQ(d.count, 1);
  EXPECT_GT(std::abs(d.directions.col(0).x()), 0.99);
  EXPECT_LT(d.min_normalized_eigenvalue, 0.01);
  // Normals in every direction: nothing degenerate.
  Eigen::Matrix<double, 6, 6> full = Eigen::Matrix<double, 6, 6>::Identity();
  EXPECT_EQ(degenerate_translation_directions(full, 0.01).count, 0);
  // No information at all: every direction.
  EXPECT_EQ(degenerate_translation_directions(Eigen::Matrix<double, 6, 6>::Zero(), 0.01).count, 3);
  EXPECT_THROW(degenerate_translation_directions(full, -1.0), std::invalid_argument);
  EXPECT_THROW(WellConditionedModel(model, std::nan("")), std::invalid_argument);
}

TEST(WellConditionedModel, KeepsTheConstrainedDirectionsAndLeavesTheAxisAlone) {
  sensors::Rng rng(5);
  const Eigen::Vector3d start(0.0, 0.3, -0.2), target = Eigen::Vector3d::Zero();
  PlaneRows rows(tunnel_rows(rng), target);

  Ieskf full = filter_at(start);
  full.update(rows);
  Ieskf projected = filter_at(start);
  WellConditionedModel well_conditioned(rows, 0.01);
  const UpdateReport u = projected.update(well_conditioned);
  ASSERT_TRUE(u.applied);
  EXPECT_EQ(well_conditioned.degenerate().count, 1);

  // Lateral and vertical: registered by both to the walls and the floor.
  for (int k : {1, 2}) {
    EXPECT_NEAR(projected.state().p_world_body(k), target(k), 0.01) << k;
    EXPECT_NEAR(full.state().p_world_body(k), target(k), 0.01) << k;
  }
  // Along the axis: the full update follows the biased near-axial rows; the projected one does
  // not move x, and its x variance is the prior's.
  // (The axis is estimated from the rows: it is tilted by their noise, so x moves by a little.)
  EXPECT_GT(full.state().p_world_body.x() - start.x(), 0.3);
  EXPECT_NEAR(projected.state().p_world_body.x(), start.x(), 0.02);
  EXPECT_NEAR(projected.covariance()(StateIndex::kPos, StateIndex::kPos), 0.25, 0.01);
  EXPECT_LT(full.covariance()(StateIndex::kPos, StateIndex::kPos), 0.1);
  // ...while y and z are as tight as with the full rows.
  EXPECT_LT(projected.covariance()(StateIndex::kPos + 1, StateIndex::kPos + 1), 1e-4);
}

TEST(WellConditionedModel, PassesAWellConditionedProblemThrough) {
  std::vector<PlaneRows::Row> rows;
  for (int i = 0; i < 30; ++i) {
    rows.push_back({Eigen::Vector3d::Unit(i % 3), 0.01 * (i % 5)});
  }
  PlaneRows model(rows, Eigen::Vector3d(0.1, -0.2, 0.05));
  Ieskf full = filter_at(Eigen::Vector3d::Zero());
  full.update(model);
  Ieskf projected = filter_at(Eigen::Vector3d::Zero());
  WellConditionedModel well_conditioned(model, 0.01);
  projected.update(well_conditioned);
  EXPECT_EQ(well_conditioned.degenerate().count, 0);
  EXPECT_TRUE(projected.state().p_world_body.isApprox(full.state().p_world_body, 1e-12));
  EXPECT_TRUE(projected.covariance().isApprox(full.covariance(), 1e-12));
}

}  // namespace
}  // namespace afrlio::fusion
