#include "tools/run/run_folder.hpp"

#include <charconv>
#include <sstream>
#include <stdexcept>

#include "tools/io/atomic_write.hpp"
#include "tools/io/metrics_json.hpp"
#include "tools/io/tum.hpp"

namespace afrlio::tools {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "nan";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

StampedPose stamped(double t, const Eigen::Isometry3d& T) {
  return {t, T.translation(), Eigen::Quaterniond(T.linear()).normalized()};
}

}  // namespace

void begin_run_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw std::runtime_error(dir.string() + ": cannot create the run folder" +
                             (ec ? ": " + ec.message() : ""));
  std::filesystem::remove(dir / "metrics.json", ec);
  mark_run_incomplete(dir, "the run is in progress");
}

void mark_run_incomplete(const std::filesystem::path& dir, const std::string& reason) {
  std::string missing;
  for (const char* f : {"groundtruth.tum", "estimate.tum", "online.tum", "odometry.tum",
                        "timeline.csv", "metrics.json"}) {
    std::error_code ec;
    if (!std::filesystem::exists(dir / f, ec)) missing += std::string(" ") + f;
  }
  write_file_atomically(dir / kIncompleteMarker,
                        "This run folder is incomplete: " + reason + ".\nMissing:" + missing + "\n");
}

bool run_folder_complete(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(dir / "metrics.json", ec) &&
         !std::filesystem::exists(dir / kIncompleteMarker, ec);
}

void write_run_tables(const std::filesystem::path& dir, const std::vector<FrameRecord>& frames,
                      const std::vector<double>& position_errors,
                      const std::vector<GpsRecord>& gps) {
  Trajectory gt, est, online, odom;
  for (const auto& f : frames) {
    gt.push_back(stamped(f.t, f.T_world_body_true));
    est.push_back(stamped(f.t, f.T_world_body_est));
    online.push_back(stamped(f.t, f.T_world_body_online));
    odom.push_back(stamped(f.t, f.T_odom_body));
  }
  write_tum(dir / "groundtruth.tum", gt);
  write_tum(dir / "estimate.tum", est);
  write_tum(dir / "online.tum", online);
  write_tum(dir / "odometry.tum", odom);

  // The GNSS epoch of each frame: the latest one in (previous frame, this frame].
  std::ostringstream tl;
  tl << "t,mode,gt_lidar_degraded,degradation_score,n_lidar,n_lidar_removed,n_radar_static,"
        "n_radar_dynamic,n_radar_noise,ego_velocity_error,gps_available,gps_outlier_gt,"
        "gps_lambda,gps_class,gps_weight,position_error\n";
  std::size_t g = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    const GpsRecord* fix = nullptr;
    while (g < gps.size() && gps[g].t <= f.t + 1e-9) fix = &gps[g++];
    tl << num(f.t) << "," << (f.mode == fusion::Mode::kLidar ? "lidar" : "radar") << ","
       << (f.gt_lidar_degraded ? 1 : 0) << "," << num(f.degradation_score) << "," << f.n_lidar
       << "," << f.n_lidar_removed << "," << f.n_radar_static << "," << f.n_radar_dynamic << ","
       << f.n_radar_noise << "," << num(f.ego_velocity_error) << ","
       << (fix && fix->fix ? 1 : 0) << "," << (fix && fix->outlier_gt ? 1 : 0) << ","
       << num(fix ? fix->lambda : kNaN) << "," << (fix ? fix->cls : "none") << ","
       << num(fix ? fix->weight : kNaN) << ","
       << num(i < position_errors.size() ? position_errors[i] : kNaN) << "\n";
  }
  write_file_atomically(dir / "timeline.csv", tl.str());

  std::ostringstream gc;
  gc << "t,x,y,z,class,weight,lambda,outlier_gt\n";
  for (const auto& r : gps) {
    if (!r.fix) continue;
    gc << num(r.t) << "," << num(r.p_enu.x()) << "," << num(r.p_enu.y()) << ","
       << num(r.p_enu.z()) << "," << r.cls << "," << num(r.weight) << "," << num(r.lambda) << ","
       << (r.outlier_gt ? 1 : 0) << "\n";
  }
  write_file_atomically(dir / "gps.csv", gc.str());
}

void finish_run_folder(const std::filesystem::path& dir, const nlohmann::json& metrics) {
  write_metrics_json(dir / "metrics.json", metrics);
  std::error_code ec;
  std::filesystem::remove(dir / kIncompleteMarker, ec);
  if (ec) throw std::runtime_error((dir / kIncompleteMarker).string() + ": cannot remove");
}

}  // namespace afrlio::tools
