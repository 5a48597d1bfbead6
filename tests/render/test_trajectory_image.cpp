// trajectory.png: the map transform is the one the pixels were drawn with (ground truth where
// its poses project), the estimate's colour follows the odometry mode, nothing of the estimate is
// drawn beyond the world's bounds, and the same folder gives the same bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>
#include <utility>

#include "tests/render/pixels.hpp"
#include "tests/render/run_folder.hpp"
#include "tools/render/palette.hpp"
#include "tools/render/png_io.hpp"
#include "tools/render/render_run.hpp"
#include "tools/render/trajectory_image.hpp"

namespace afrlio::tests {
namespace {

namespace pal = tools::palette;
using Eigen::Vector2d;

std::string bytes_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Vector2d xy(const tools::StampedPose& p) { return p.p_world_body.head<2>(); }

// Distance from a pixel to the projected polyline.
double distance_to(const std::vector<Vector2d>& line, const Vector2d& p) {
  double best = 1e18;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Vector2d a = line[i - 1], d = line[i] - a;
    const double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * d - p).norm());
  }
  return best;
}

class TrajectoryImage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new TempDir("traj");
    truth_ = new SyntheticTruth(write_run_folder(folder_->path()));
    tools::RenderOptions only;
    only.draw_scene = only.draw_timeline = false;
    tools::render_run(folder_->path(), only);
    image_ = new tools::Image(tools::read_png(folder_->path() / "trajectory.png"));
    run_ = new tools::RunData(tools::load_run(folder_->path()));
    layout_ = new tools::TrajectoryLayout(tools::trajectory_layout(*run_, only.trajectory));
  }
  static void TearDownTestSuite() {
    delete layout_;
    delete run_;
    delete image_;
    delete truth_;
    delete folder_;
  }
  static TempDir* folder_;
  static SyntheticTruth* truth_;
  static tools::Image* image_;
  static tools::RunData* run_;  // the estimate as drawn (SE(3)-aligned)
  static tools::TrajectoryLayout* layout_;
};
TempDir* TrajectoryImage::folder_ = nullptr;
SyntheticTruth* TrajectoryImage::truth_ = nullptr;
tools::Image* TrajectoryImage::image_ = nullptr;
tools::RunData* TrajectoryImage::run_ = nullptr;
tools::TrajectoryLayout* TrajectoryImage::layout_ = nullptr;

TEST_F(TrajectoryImage, HasTheRequiredSize) {
  EXPECT_GE(image_->width, 1600);
  EXPECT_GE(image_->height, 1200);
  EXPECT_EQ(image_->width, 1800);
  EXPECT_EQ(image_->height, 1350);
}

TEST_F(TrajectoryImage, GroundTruthColourLiesWhereThePosesProject) {
  const tools::MapView& v = layout_->view;
  // The ground truth is visible (8 px wide under a 3.5 px estimate offset by 0.3 m) at every pose.
  int missing = 0;
  for (std::size_t i = 0; i < truth_->groundtruth.size(); i += 5)
    if (!colour_near(*image_, v.to_pixel(xy(truth_->groundtruth[i])), 5.0, pal::kGroundTruth)) ++missing;
  EXPECT_EQ(missing, 0);
  // And nowhere else in the map: every pixel of its colour is within its width (plus the start
  // and end markers) of the projected path. A wrong transform (flipped y, shifted origin) fails.
  std::vector<Vector2d> line;
  for (const auto& p : truth_->groundtruth) line.push_back(v.to_pixel(xy(p)));
  std::size_t stray = 0, on_path = 0;
  count_where(*image_, static_cast<int>(v.panel.x0), static_cast<int>(v.panel.y0),
              static_cast<int>(v.panel.x1), static_cast<int>(v.panel.y1),
              [&](int x, int y, tools::Rgb c) {
                if (c != pal::kGroundTruth) return false;
                (distance_to(line, {x + 0.5, y + 0.5}) <= 14.0 ? on_path : stray)++;
                return true;
              });
  EXPECT_EQ(stray, 0u);
  EXPECT_GT(on_path, 1000u);  // about 2 px on each side of a 1160 px long path
}

TEST_F(TrajectoryImage, EstimateColourFollowsTheMode) {
  const tools::MapView& v = layout_->view;
  ASSERT_TRUE(run_->estimate_aligned);
  const auto& est = run_->estimate;
  int checked = 0;
  for (std::size_t i = 1; i + 1 < est.size(); ++i) {
    const int k = static_cast<int>(i);
    if (std::abs(k - truth_->first_radar) <= 3 || std::abs(k - truth_->first_lidar_again) <= 3) continue;
    const Vector2d mid = v.to_pixel(0.5 * (xy(est[i]) + xy(est[i + 1])));
    // The start and end markers are drawn over the path.
    if ((mid - v.to_pixel(xy(truth_->groundtruth.front()))).norm() < 14.0 ||
        (mid - v.to_pixel(xy(truth_->groundtruth.back()))).norm() < 14.0)
      continue;
    const bool radar = truth_->modes[i] == tools::OdometryMode::kRadar;
    const tools::Rgb want = radar ? pal::kEstimateRadar : pal::kEstimateLidar;
    const tools::Rgb other = radar ? pal::kEstimateLidar : pal::kEstimateRadar;
    ASSERT_TRUE(colour_near(*image_, mid, 1.0, want)) << "frame " << i;
    ASSERT_FALSE(colour_near(*image_, mid, 1.5, other)) << "frame " << i;
    ++checked;
  }
  EXPECT_GT(checked, 880);
  // The colour changes at the switches: radar right after the first, LiDAR right after the second.
  const auto at = [&](int k) { return v.to_pixel(0.5 * (xy(est[static_cast<std::size_t>(k)]) +
                                                        xy(est[static_cast<std::size_t>(k + 1)]))); };
  EXPECT_TRUE(colour_near(*image_, at(truth_->first_radar - 5), 1.0, pal::kEstimateLidar));
  EXPECT_TRUE(colour_near(*image_, at(truth_->first_radar + 5), 1.0, pal::kEstimateRadar));
  EXPECT_TRUE(colour_near(*image_, at(truth_->first_lidar_again - 5), 1.0, pal::kEstimateRadar));
  EXPECT_TRUE(colour_near(*image_, at(truth_->first_lidar_again + 5), 1.0, pal::kEstimateLidar));
}

TEST_F(TrajectoryImage, GnssFixesAreDrawnByClassWithRejectedOnesCrossed) {
  const auto fixes = tools::read_gps_csv(folder_->path() / "gps.csv");
  // The scene is long and thin, so the map has details; one shows the fixes rejected at the
  // tunnel portal x = 40 m, where 0.4 m apart they are 7 px apart (on the overview 2 px: there
  // only their crosses stand out, the discs under their neighbours' crosses).
  const auto shown = std::find_if(layout_->details.begin(), layout_->details.end(), [](const tools::MapDetail& d) {
    return d.caption.find("rejected GNSS fixes") != std::string::npos;
  });
  ASSERT_NE(shown, layout_->details.end());
  const tools::MapView& detail = shown->view;
  int abnormal = 0, in_detail = 0;
  for (const auto& f : fixes) {
    if (f.gps_class != tools::GpsClass::kAbnormal) continue;
    // Abnormal fixes here are 4 m off the path, clear of the trajectories.
    EXPECT_TRUE(colour_near(*image_, layout_->view.to_pixel(f.p_world.head<2>()), 3.0, pal::kGpsRejectedMark));
    ++abnormal;
    const Vector2d px = detail.to_pixel(f.p_world.head<2>());
    if (!detail.panel.contains(px.x() - 8.0, px.y() - 8.0) || !detail.panel.contains(px.x() + 8.0, px.y() + 8.0))
      continue;
    EXPECT_TRUE(colour_near(*image_, px, 6.0, pal::kGpsAbnormal)) << f.p_world.transpose();
    EXPECT_TRUE(colour_near(*image_, px, 3.0, pal::kGpsRejectedMark)) << f.p_world.transpose();
    ++in_detail;
  }
  EXPECT_GT(abnormal, 5);
  EXPECT_GT(in_detail, 5);
}

TEST(TrajectoryImageBounds, NoEstimatePixelBeyondTheGround) {
  TempDir folder("bounds");
  SyntheticRun cfg;
  cfg.diverge = true;  // the estimate runs off to y = +600 m; the ground ends at y = 60 m
  const SyntheticTruth truth = write_run_folder(folder.path(), cfg);
  tools::RenderOptions only;
  only.draw_scene = only.draw_timeline = false;
  tools::render_run(folder.path(), only);
  const tools::Image img = tools::read_png(folder.path() / "trajectory.png");
  const tools::TrajectoryLayout L = tools::trajectory_layout(tools::load_run(folder.path()), only.trajectory);
  const tools::MapView& v = L.view;
  // The map shows off-world area beyond the ground's edge, where the estimate would pass.
  ASSERT_GT(v.world.max().y(), L.ground.max().y() + 10.0);
  const Vector2d g_lo = v.to_pixel(L.ground.min()), g_hi = v.to_pixel(L.ground.max());
  const auto is_estimate = [](tools::Rgb c) {
    return c == pal::kEstimateLidar || c == pal::kEstimateRadar;
  };
  const std::size_t outside = count_where(
      img, static_cast<int>(v.panel.x0), static_cast<int>(v.panel.y0), static_cast<int>(v.panel.x1),
      static_cast<int>(v.panel.y1), [&](int x, int y, tools::Rgb c) {
        const bool beyond = x + 1 < g_lo.x() || x > g_hi.x() || y + 1 < g_hi.y() || y > g_lo.y();
        return beyond && is_estimate(c);
      });
  EXPECT_EQ(outside, 0u);
  // Not vacuous: the estimate is drawn right up to the edge it crosses.
  std::size_t near_edge = 0;
  const tools::RunData run = tools::load_run(folder.path());
  for (const auto& p : run.estimate)
    if (p.p_world_body.y() > 40.0 && p.p_world_body.y() < 58.0 &&
        colour_near(img, v.to_pixel(xy(p)), 1.5, pal::kEstimateLidar))
      ++near_edge;
  EXPECT_GE(near_edge, 3u);
}

// Pixels of the estimate's colours (either mode) within `radius` of each of `poses`, projected.
int estimate_pixels_at(const tools::Image& img, const tools::MapView& v,
                       const tools::Trajectory& poses, double radius) {
  int hits = 0;
  for (std::size_t i = 0; i < poses.size(); i += 10)
    if (colour_near(img, v.to_pixel(xy(poses[i])), radius, pal::kEstimateLidar) ||
        colour_near(img, v.to_pixel(xy(poses[i])), radius, pal::kEstimateRadar))
      ++hits;
  return hits;
}

TEST(TrajectoryImageAlignment, EstimateIsDrawnAlignedAsForTheApe) {
  // The estimate is written in a frame turned by 25 degrees and shifted 30 m: the SE(3)
  // alignment of the APE puts it back on the ground truth, and so does the image.
  TempDir folder("align");
  SyntheticRun cfg;
  cfg.est_yaw_deg = 25.0;
  cfg.est_shift = {12.0, -30.0};
  const SyntheticTruth truth = write_run_folder(folder.path(), cfg);
  const tools::RunData run = tools::load_run(folder.path());
  ASSERT_TRUE(run.estimate_aligned);
  ASSERT_TRUE(run.odometry_aligned);
  ASSERT_EQ(run.estimate.size(), truth.groundtruth.size());
  for (std::size_t i = 0; i < run.estimate.size(); ++i) {
    // Aligned, the estimate is the ground truth plus its constant 0.3 m offset, which the
    // translation of the alignment removes too.
    ASSERT_NEAR((run.estimate[i].p_world_body - truth.groundtruth[i].p_world_body).norm(), 0.0, 1e-4)
        << "pose " << i;
  }
  tools::RenderOptions only;
  only.draw_scene = only.draw_timeline = false;
  tools::render_run(folder.path(), only);
  const tools::Image img = tools::read_png(folder.path() / "trajectory.png");
  const tools::MapView& v = tools::trajectory_layout(run, only.trajectory).view;
  const int n = static_cast<int>((truth.groundtruth.size() + 9) / 10);
  // On the ground truth at (nearly) every pose, nowhere near where it was written.
  EXPECT_GE(estimate_pixels_at(img, v, truth.groundtruth, 1.5), n - 2);
  EXPECT_LE(estimate_pixels_at(img, v, truth.estimate, 1.5), 2);
}

TEST(TrajectoryImageAlignment, WithoutAnAlignmentTheEstimateIsDrawnAsWritten) {
  // All poses on one line: the positions cannot fix a rotation (evo refuses too), so the
  // estimate is drawn as written, 3 m to the left of the ground truth.
  TempDir folder("noalign");
  SyntheticRun cfg;
  cfg.straight = true;
  cfg.lateral_offset = 3.0;
  const SyntheticTruth truth = write_run_folder(folder.path(), cfg);
  const tools::RunData run = tools::load_run(folder.path());
  EXPECT_FALSE(run.estimate_aligned);
  for (std::size_t i = 0; i < run.estimate.size(); ++i)
    ASSERT_EQ(run.estimate[i].p_world_body, truth.estimate[i].p_world_body);
  tools::RenderOptions only;
  only.draw_scene = only.draw_timeline = false;
  tools::render_run(folder.path(), only);
  const tools::Image img = tools::read_png(folder.path() / "trajectory.png");
  const tools::MapView& v = tools::trajectory_layout(run, only.trajectory).view;
  ASSERT_GT(3.0 * v.px_per_m, 8.0);  // the offset is wider than the lines
  const int n = static_cast<int>((truth.estimate.size() + 9) / 10);
  EXPECT_GE(estimate_pixels_at(img, v, truth.estimate, 1.0), n - 2);
}

// Pixels of the text colour in the rows of the scale bar's segments (8 px tall, 30 px above the
// panel's bottom), in the bottom-left and bottom-right corners of the overview.
std::pair<std::size_t, std::size_t> scale_bar_pixels(const tools::Image& img, const tools::MapView& v) {
  const auto dark = [](int, int, tools::Rgb c) { return c == pal::kText; };
  const int y0 = static_cast<int>(v.panel.y1) - 29, y1 = static_cast<int>(v.panel.y1) - 23;
  const int xl = static_cast<int>(v.panel.x0), xr = static_cast<int>(v.panel.x1);
  return {count_where(img, xl, y0, xl + 320, y1, dark), count_where(img, xr - 320, y0, xr, y1, dark)};
}

TEST(TrajectoryImageScaleBar, LeavesTheCornerThePathStartsIn) {
  // The demo's road starts at the bottom-left of its overview (x = -10, y = -25 m): the scale bar
  // goes to the bottom-right. The synthetic drive keeps to the middle: bottom-left, as by default.
  TempDir a("scalebar-demo"), b("scalebar-synthetic");
  write_run_folder_for_scenario(a.path(), std::filesystem::path(AFRLIO_SOURCE_DIR) / "scenarios" / "demo.yaml");
  write_run_folder(b.path());
  tools::RenderOptions only;
  only.draw_scene = only.draw_timeline = false;
  for (const auto* dir : {&a, &b}) tools::render_run(dir->path(), only);
  const auto [demo_left, demo_right] = scale_bar_pixels(
      tools::read_png(a.path() / "trajectory.png"), tools::trajectory_layout(tools::load_run(a.path()), {}).view);
  const auto [syn_left, syn_right] = scale_bar_pixels(
      tools::read_png(b.path() / "trajectory.png"), tools::trajectory_layout(tools::load_run(b.path()), {}).view);
  std::printf("[scale bar] dark pixels left / right: demo %zu / %zu, synthetic %zu / %zu\n", demo_left, demo_right,
              syn_left, syn_right);
  EXPECT_GT(demo_right, 300u);
  EXPECT_LT(demo_left, demo_right / 3);
  EXPECT_GT(syn_left, 300u);
  EXPECT_LT(syn_right, syn_left / 3);
}

TEST(TrajectoryImageDeterminism, SameFolderSameBytes) {
  TempDir a("det-a"), b("det-b");
  write_run_folder(a.path());
  write_run_folder(b.path());
  tools::render_run(a.path());
  const std::string first_traj = bytes_of(a.path() / "trajectory.png");
  const std::string first_scene = bytes_of(a.path() / "scene.png");
  const std::string first_timeline = bytes_of(a.path() / "timeline.png");
  tools::render_run(a.path());  // again, into the same folder
  tools::render_run(b.path());  // and a copy of the folder elsewhere
  for (const char* name : {"trajectory.png", "scene.png", "timeline.png"}) {
    EXPECT_EQ(bytes_of(a.path() / name), bytes_of(b.path() / name)) << name;
  }
  EXPECT_EQ(bytes_of(a.path() / "trajectory.png"), first_traj);
  EXPECT_EQ(bytes_of(a.path() / "scene.png"), first_scene);
  EXPECT_EQ(bytes_of(a.path() / "timeline.png"), first_timeline);
  // And a different run gives a different image.
  SyntheticRun other;
  other.radar_from = 0.3;
  write_run_folder(b.path(), other);
  tools::render_run(b.path());
  EXPECT_NE(bytes_of(b.path() / "trajectory.png"), first_traj);
}

TEST(TrajectoryImageDeterminism, ConcurrentRendersGiveTheSameBytes) {
  // Runs in parallel threads (montecarlo --jobs) take turns on the offscreen context.
  TempDir a("par-a"), b("par-b");
  write_run_folder(a.path());
  write_run_folder(b.path());
  std::thread ta([&] { tools::render_run(a.path()); });
  std::thread tb([&] { tools::render_run(b.path()); });
  ta.join();
  tb.join();
  for (const char* name : {"trajectory.png", "scene.png", "timeline.png"})
    EXPECT_EQ(bytes_of(a.path() / name), bytes_of(b.path() / name)) << name;
}

}  // namespace
}  // namespace afrlio::tests
