// trajectory.png of a long, thin scene: the overview becomes a strip and zoomed details show the
// largest error and the rejected GNSS fixes (tools/render/map_details.hpp); a compact scene keeps
// the one map.
#include <gtest/gtest.h>

#include "tests/render/pixels.hpp"
#include "tests/render/run_folder.hpp"
#include "tools/render/map_details.hpp"
#include "tools/render/palette.hpp"
#include "tools/render/png_io.hpp"
#include "tools/render/render_run.hpp"
#include "tools/render/trajectory_image.hpp"

namespace afrlio::tests {
namespace {

using Eigen::Vector2d;

Vector2d xy(const tools::StampedPose& p) { return p.p_world_body.head<2>(); }

bool overlaps(const tools::Rect& a, const tools::Rect& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

TEST(MapDetails, LongSceneGetsAStripAndDetailsOfTheErrorAndTheRejectedFixes) {
  // 200 m along x, 12 m across: a square map would be 80% empty. The estimate's error peaks at
  // x = 80 m (the bump); rejected fixes gather at the portals x = 40 and 70 m.
  TempDir folder("details");
  SyntheticRun cfg;
  cfg.error_bump = 2.0;
  const SyntheticTruth truth = write_run_folder(folder.path(), cfg);
  tools::RenderOptions only;
  only.draw_scene = only.draw_timeline = false;
  tools::render_run(folder.path(), only);
  const tools::Image img = tools::read_png(folder.path() / "trajectory.png");
  const tools::RunData run = tools::load_run(folder.path());
  const tools::TrajectoryLayout L = tools::trajectory_layout(run, only.trajectory);

  ASSERT_EQ(L.details.size(), 2u);
  const tools::MapView& overview = L.view;
  EXPECT_LT(overview.panel.height(), 0.4 * (only.trajectory.height - 185.0));  // a strip
  for (const auto& p : truth.groundtruth) ASSERT_TRUE(overview.world.contains(xy(p)));
  for (const tools::MapDetail& d : L.details) {
    EXPECT_FALSE(overlaps(d.view.panel, overview.panel));
    EXPECT_GT(d.view.panel.y0, overview.panel.y1);
    EXPECT_GT(d.view.px_per_m, 2.0 * overview.px_per_m);  // zoomed in
  }
  EXPECT_FALSE(overlaps(L.details[0].view.panel, L.details[1].view.panel));

  // A: the largest error, at frame 0.8 n (x = 80 m), as the estimate is drawn (aligned).
  const tools::MapDetail& a = L.details[0];
  EXPECT_EQ(a.letter, 'A');
  EXPECT_NE(a.caption.find("largest error"), std::string::npos) << a.caption;
  const Vector2d bump = xy(truth.groundtruth[800]);
  EXPECT_TRUE(a.view.world.contains(bump));
  EXPECT_NEAR(a.view.world.center().x(), bump.x(), 1.0);
  // B: the rejected fixes away from A: the portal at x = 40 m (the one at 70 m is within A's reach).
  const tools::MapDetail& b = L.details[1];
  EXPECT_NE(b.caption.find("rejected GNSS fixes"), std::string::npos) << b.caption;
  EXPECT_NEAR(b.view.world.center().x(), 40.0, 6.0);

  // Each detail is drawn with its own transform: the ground truth lies where its poses project.
  for (const tools::MapDetail& d : L.details) {
    int inside = 0, missing = 0;
    for (const auto& p : truth.groundtruth) {
      const Vector2d px = d.view.to_pixel(xy(p));
      if (!d.view.panel.contains(px.x() - 12.0, px.y() - 12.0) || !d.view.panel.contains(px.x() + 12.0, px.y() + 12.0))
        continue;
      ++inside;
      if (!colour_near(img, px, 5.0, tools::palette::kGroundTruth)) ++missing;
    }
    EXPECT_GT(inside, 50) << d.caption;
    EXPECT_EQ(missing, 0) << d.caption;
  }
}

TEST(MapDetails, AnErrorTooSmallToSeeGetsNoDetail) {
  // The estimate 0.3 m off, which the alignment removes: the details are the rejected fixes at
  // the first portal (x = 40 m; the second's as many come later) and the first switch to radar
  // mode (frame 400, x = 0 m).
  TempDir folder("details-small");
  const SyntheticTruth truth = write_run_folder(folder.path());
  const tools::TrajectoryLayout L = tools::trajectory_layout(tools::load_run(folder.path()), {});
  ASSERT_EQ(L.details.size(), 2u);
  EXPECT_NE(L.details[0].caption.find("A  15 of 30 rejected GNSS fixes"), std::string::npos) << L.details[0].caption;
  EXPECT_NEAR(L.details[0].view.world.center().x(), 37.0, 3.0);
  EXPECT_NE(L.details[1].caption.find("B  first switch to radar mode at 40.0 s"), std::string::npos)
      << L.details[1].caption;
  EXPECT_NEAR(L.details[1].view.world.center().x(), xy(truth.groundtruth[400]).x(), 1.0);
}

TEST(MapDetails, CompactSceneKeepsOneMap) {
  // The diverging estimate widens the content to 66 m across 200 m: not thin enough for a strip.
  TempDir folder("details-compact");
  SyntheticRun cfg;
  cfg.diverge = true;
  write_run_folder(folder.path(), cfg);
  const tools::RunData run = tools::load_run(folder.path());
  const tools::TrajectoryLayout L = tools::trajectory_layout(run, {});
  EXPECT_TRUE(L.details.empty());
  EXPECT_GT(L.view.panel.height(), 1000.0);
}

// A run in memory: the ground truth along +y (north) for `length` m, the estimate on it but for
// an error of `bump` m at y = bump_at; fixes every 10 m, rejected within 10 m of `rejected_at`.
tools::RunData north_run(double length, double bump_at, double bump, double rejected_at) {
  tools::RunData run;
  for (int k = 0; k * 0.5 <= length; ++k) {
    tools::StampedPose p;
    p.t = 0.1 * k;
    p.p_world_body = {0.0, 0.5 * k, 0.0};
    run.groundtruth.push_back(p);
    p.p_world_body.x() += std::abs(0.5 * k - bump_at) < 1.0 ? bump : 0.01;
    run.estimate.push_back(p);
    run.estimate_modes.push_back(tools::OdometryMode::kLidar);
    if (k % 20 == 0) {
      tools::GpsFixRecord f;
      f.t = p.t;
      f.p_world = {1.0, 0.5 * k, 0.0};
      const bool bad = std::abs(0.5 * k - rejected_at) <= 10.0;
      f.gps_class = bad ? tools::GpsClass::kAbnormal : tools::GpsClass::kNormal;
      f.weight = bad ? 0.0 : 1.0;
      run.gps.push_back(f);
    }
  }
  return run;
}

TEST(MapDetails, TallSceneStacksTheDetailsBesideTheStrip) {
  const tools::RunData run = north_run(1500.0, 900.0, 3.0, 300.0);
  Eigen::AlignedBox2d content;
  for (const auto& p : run.groundtruth) content.extend(xy(p));
  const tools::Rect panel{95.0, 110.0, 1380.0, 1275.0};
  const tools::MapPanels m = tools::layout_map_panels(content, panel, run);
  ASSERT_EQ(m.details.size(), 2u);
  EXPECT_LT(m.overview.panel.width(), 0.4 * panel.width());
  EXPECT_DOUBLE_EQ(m.overview.panel.height(), panel.height());
  EXPECT_TRUE(m.overview.world.contains(content));
  const tools::MapDetail& a = m.details[0];
  const tools::MapDetail& b = m.details[1];
  EXPECT_NEAR(a.view.world.center().y(), 900.0, 1.0);  // the error
  EXPECT_NEAR(b.view.world.center().y(), 300.0, 5.0);  // the rejected fixes
  EXPECT_NE(a.caption.find("3.00 m"), std::string::npos) << a.caption;
  EXPECT_NE(b.caption.find("3 of 3 rejected"), std::string::npos) << b.caption;
  EXPECT_GT(a.view.panel.x0, m.overview.panel.x1);
  EXPECT_GT(b.view.panel.y0, a.view.panel.y1);  // stacked
  for (const tools::MapDetail& d : m.details) {
    EXPECT_LE(d.view.panel.x1, panel.x1 + 1e-9);
    EXPECT_LE(d.view.panel.y1, panel.y1 + 1e-9);
  }
  // The same inputs, the same layout.
  const tools::MapPanels again = tools::layout_map_panels(content, panel, run);
  EXPECT_EQ(again.details[1].caption, b.caption);
  EXPECT_EQ(again.details[0].view.world.min(), a.view.world.min());
}

TEST(MapDetails, WithoutRejectedFixesTheSecondDetailIsTheFirstRadarSwitch) {
  tools::RunData run = north_run(1500.0, 900.0, 3.0, -100.0);  // no fix rejected
  for (std::size_t i = 0; i < run.estimate_modes.size(); ++i)
    if (run.estimate[i].p_world_body.y() >= 400.0 && run.estimate[i].p_world_body.y() < 600.0)
      run.estimate_modes[i] = tools::OdometryMode::kRadar;
  Eigen::AlignedBox2d content;
  for (const auto& p : run.groundtruth) content.extend(xy(p));
  const tools::MapPanels m = tools::layout_map_panels(content, {95.0, 110.0, 1380.0, 1275.0}, run);
  ASSERT_EQ(m.details.size(), 2u);
  EXPECT_NE(m.details[1].caption.find("first switch to radar mode"), std::string::npos) << m.details[1].caption;
  EXPECT_NEAR(m.details[1].view.world.center().y(), 400.0, 1.0);
}

}  // namespace
}  // namespace afrlio::tests
