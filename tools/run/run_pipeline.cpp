#include "tools/run/run_pipeline.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "fusion/pose_graph_backend.hpp"
#include "sim/bridge.hpp"
#include "tools/eval/evaluate.hpp"
#include "tools/io/atomic_write.hpp"
#include "tools/run/final_trajectory.hpp"
#include "tools/run/run_folder.hpp"
#include "tools/run/run_metrics.hpp"
#include "tools/run/scene_map.hpp"
#include "tools/run/truth_metrics.hpp"
#include "tools/scenario/simulation.hpp"

namespace afrlio::tools {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

Eigen::Isometry3d pose_of(const sensors::BodyState& b) { return b.T_world_body(); }

// Least-squares rotation about z and translation taking est's positions onto ref's (pose k with
// pose k; the frames share their stamps). Nullopt for fewer than two poses or a vertical line.
std::optional<Eigen::Isometry3d> yaw_translation_alignment(const Trajectory& ref,
                                                           const Trajectory& est) {
  const std::size_t n = std::min(ref.size(), est.size());
  if (n < 2) return std::nullopt;
  Eigen::Vector3d c_ref = Eigen::Vector3d::Zero(), c_est = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    c_ref += ref[i].p_world_body;
    c_est += est[i].p_world_body;
  }
  c_ref /= double(n);
  c_est /= double(n);
  double sin_sum = 0.0, cos_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d a = est[i].p_world_body - c_est, b = ref[i].p_world_body - c_ref;
    sin_sum += a.x() * b.y() - a.y() * b.x();
    cos_sum += a.x() * b.x() + a.y() * b.y();
  }
  if (!std::isfinite(sin_sum) || !std::isfinite(cos_sum) || std::hypot(sin_sum, cos_sum) < 1e-12)
    return std::nullopt;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::atan2(sin_sum, cos_sum), Eigen::Vector3d::UnitZ()).matrix();
  T.translation() = c_ref - T.linear() * c_est;
  return T;
}

void copy_scenario(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::error_code ec;
  std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) throw std::runtime_error(to.string() + ": cannot copy the scenario: " + ec.message());
}

// The covariance of the odometry increment between two frames, [dtheta; dp]. A LiDAR-inertial
// filter's absolute covariance hardly grows, so Sigma_cur - Sigma_prev understates how much an
// increment drifts. A drift model per metre travelled is its floor: sigma_p = 0.2 mm + 0.02% of
// the distance, sigma_theta = 0.01 mrad + 0.01 mrad per metre, per axis; the larger of the two is
// kept. Sized on tunnel_gnss, GPS off: the front end ends 0.07 m off after 760 m (0.01%; the
// radar mode keeps the LiDAR's well-conditioned directions since session 6). Ten times looser
// (the floor sized for the 0.1% drift before) let the fixes' own 1-1.5 m biases into the window:
// adaptive 0.063 m against 0.032 m GPS off; at this floor 0.020 m in session 6 (campus_static
// 0.088 m, highway_tunnel 0.152 m, demo 0.109 m). Much looser still (1% and 1 mrad/m) the graph
// turned the poses by 2-3 deg to fit the fixes after the tunnel.
fusion::Matrix6d increment_covariance(const fusion::FrameEstimate& prev,
                                      const fusion::FrameEstimate& cur) {
  // The eigenvalue floor only keeps the matrix positive definite (1e-12: 1 micro-rad, 1 micro-m);
  // at 1e-8 it had been a 0.1 mrad random walk per frame on every rotation axis, five to ten
  // times the drift model below, which let the final smoothing of tunnel_gnss tilt the
  // trajectory towards the fixes after the exit (APE 0.28 m, 0.13 m now).
  fusion::Matrix6d Sigma =
      fusion::increment_covariance_from_absolute(prev.pose_cov, cur.pose_cov, 1e-12);
  const double d =
      (cur.T_world_body.translation() - prev.T_world_body.translation()).norm();
  const double sigma_theta = 1e-5 + 1e-5 * d, sigma_p = 2e-4 + 2e-4 * d;
  for (int i = 0; i < 3; ++i) {
    Sigma(i, i) = std::max(Sigma(i, i), sigma_theta * sigma_theta);
    Sigma(i + 3, i + 3) = std::max(Sigma(i + 3, i + 3), sigma_p * sigma_p);
  }
  return Sigma;
}

// APE, RPE and the per-frame position error of an estimate against the truth, as evo computes
// them (tools/eval), with the 4-DoF fallback for a straight path.
struct Accuracy {
  std::optional<double> ape, rpe;
  std::string alignment = "se3";
  std::vector<double> errors;
};

Accuracy accuracy(const Trajectory& ref, const Trajectory& est) {
  Accuracy out;
  out.errors.assign(est.size(), kNaN);
  try {
    const auto result = eval::evaluate(ref, est);
    out.ape = result.ape.rmse;
    out.rpe = result.rpe.rmse;
    for (std::size_t i = 0; i < est.size(); ++i)
      out.errors[i] = (result.alignment(est[i].p_world_body) - ref[i].p_world_body).norm();
  } catch (const eval::EvalError&) {
    // A straight path leaves the roll about its line free, and evo refuses the SE(3) alignment
    // (eval::DegenerateAlignment). Align yaw and translation instead (the 4-DoF alignment of
    // visual-inertial evaluation), say so in metrics.json; the RPE needs no alignment.
    if (const auto yaw = yaw_translation_alignment(ref, est)) {
      double sq = 0.0;
      bool finite = true;
      for (std::size_t i = 0; i < est.size(); ++i) {
        out.errors[i] = ((*yaw) * est[i].p_world_body - ref[i].p_world_body).norm();
        finite = finite && std::isfinite(out.errors[i]);
        sq += out.errors[i] * out.errors[i];
      }
      if (finite) out.ape = std::sqrt(sq / double(est.size()));
      out.alignment = "yaw_translation";
      try {
        eval::EvalOptions none;
        none.alignment = eval::Alignment::none;
        out.rpe = eval::evaluate(ref, est, none).rpe.rmse;
      } catch (const std::exception&) {
      }
    }
  } catch (const std::exception&) {
    // A non-finite estimate: the run is reported as failed.
  }
  return out;
}

}  // namespace

const char* method_name(fusion::Method m) {
  switch (m) {
    case fusion::Method::kAfrlio: return "afrlio";
    case fusion::Method::kLio: return "lio";
    case fusion::Method::kRio: return "rio";
    case fusion::Method::kLrio: return "lrio";
  }
  return "afrlio";
}

const char* gps_policy_name(fusion::GpsPolicy p) {
  switch (p) {
    case fusion::GpsPolicy::kAdaptive: return "adaptive";
    case fusion::GpsPolicy::kThreshold: return "threshold";
    case fusion::GpsPolicy::kConstant: return "constant";
    case fusion::GpsPolicy::kOff: return "off";
  }
  return "adaptive";
}

bool parse_method(const std::string& s, fusion::Method& m) {
  for (auto c : {fusion::Method::kAfrlio, fusion::Method::kLio, fusion::Method::kRio,
                 fusion::Method::kLrio})
    if (s == method_name(c)) return m = c, true;
  return false;
}

bool parse_gps_policy(const std::string& s, fusion::GpsPolicy& p) {
  for (auto c : {fusion::GpsPolicy::kAdaptive, fusion::GpsPolicy::kThreshold,
                 fusion::GpsPolicy::kConstant, fusion::GpsPolicy::kOff})
    if (s == gps_policy_name(c)) return p = c, true;
  return false;
}

RunOutcome run_scenario(const RunOptions& opt) {
  const auto wall0 = Clock::now();
  Simulation sim = load_simulation(opt.scenario, opt.seed);
  const auto& sc = sim.scenario;
  const double duration = opt.duration > 0 ? std::min(opt.duration, sc.duration) : sc.duration;

  RunOutcome outcome;
  outcome.folder = opt.out.empty()
                       ? std::filesystem::path("runs") /
                             (sc.name + "-" + method_name(opt.method) + "-" +
                              gps_policy_name(opt.gps) + "-" + std::to_string(sim.seed))
                       : opt.out;
  const auto& dir = outcome.folder;
  begin_run_folder(dir);
  copy_scenario(opt.scenario, dir / "scenario.yaml");

  sim::Bridge bridge(*sim.world, *sim.trajectory, sc.sensors, sim.seed, duration);
  const auto& rig = bridge.rig();

  fusion::OdometryConfig ocfg;
  ocfg.method = opt.method;
  fusion::Odometry odometry(ocfg, fusion::Extrinsics{rig.T_body_lidar, rig.T_body_radar});
  fusion::BackendConfig bcfg;
  bcfg.policy = opt.gps;
  bcfg.p_body_antenna = rig.T_body_antenna.translation();
  fusion::Backend backend(bcfg);

  TruthMetrics truth(sc.sensors, rig.T_body_lidar, rig.T_body_radar);
  SceneMap scene(*sim.trajectory, rig.T_body_lidar, rig.T_body_radar);
  // The frame clock: LiDAR scans, or radar frames when the robot carries no LiDAR.
  const bool lidar_clock = sc.sensors.lidar.enabled;

  std::vector<FrameRecord> frames;
  std::vector<GpsRecord> gps;
  std::vector<std::pair<double, bool>> degraded_scans;
  std::vector<double> fusion_ms;
  fusion::LidarFrameReport lidar_report;
  fusion::RadarFrameReport radar_report;
  RadarFrameScore last_radar;
  bool last_degraded = false;
  std::optional<fusion::FrameEstimate> prev_estimate;

  sim::SensorEvent ev;
  double next_progress = 0.0;
  while (bridge.next(ev)) {
    if (opt.stop && opt.stop->load()) {
      outcome.interrupted = true;
      break;
    }
    std::optional<fusion::FrameEstimate> estimate;
    const auto t0 = Clock::now();
    bool is_frame = false;
    switch (ev.kind) {
      case sim::SensorKind::kImu: odometry.add_imu(ev.imu); break;
      case sim::SensorKind::kLidar: {
        estimate = odometry.add_lidar(ev.lidar, &lidar_report);
        is_frame = lidar_clock;
        if (opt.render) scene.add_lidar(ev.lidar, ev.lidar_truth);
        last_degraded = ev.lidar_degradation.degraded;
        degraded_scans.emplace_back(ev.t, last_degraded);
        break;
      }
      case sim::SensorKind::kRadar:
        estimate = odometry.add_radar(ev.radar, &radar_report);
        is_frame = !lidar_clock;
        if (opt.render) scene.add_radar(ev.radar);
        break;
      case sim::SensorKind::kGnss: backend.add_gps(ev.gnss); break;
    }
    const double step_ms = ms_since(t0);

    if (ev.kind == sim::SensorKind::kRadar) {
      last_radar = truth.add_radar(ev.radar, ev.radar_truth, radar_report,
                                   sim.trajectory->at(ev.t));
    }
    if (ev.kind == sim::SensorKind::kGnss) {
      GpsRecord r;
      r.t = ev.t;
      r.fix = ev.gnss.fix;
      r.p_enu = ev.gnss.p_enu;
      r.outlier_gt = ev.gnss_truth.outlier;
      gps.push_back(r);
    }
    if (!is_frame || !estimate || !estimate->valid) continue;

    // Back end: every frame is an odometry sample; the increment covariance follows from the
    // filter's absolute covariances.
    fusion::OdometrySample sample;
    sample.t = estimate->t;
    sample.T_odom_body = estimate->T_world_body;
    sample.Sigma_increment = prev_estimate
                                 ? increment_covariance(*prev_estimate, *estimate)
                                 : fusion::Matrix6d::Identity() * 1e-6;
    const Eigen::Matrix3d R_world_radar = estimate->T_world_body.linear() * rig.T_body_radar.linear();
    fusion::set_sample_velocity(sample, radar_report.ego_velocity_valid,
                                R_world_radar * radar_report.v_radar,
                                R_world_radar * radar_report.v_radar_cov * R_world_radar.transpose(),
                                estimate->v_world);
    const auto tb = Clock::now();
    backend.add_odometry(sample);
    fusion_ms.push_back(step_ms + ms_since(tb));
    prev_estimate = estimate;

    FrameRecord f;
    f.t = estimate->t;
    f.mode = estimate->mode;
    f.gt_lidar_degraded = last_degraded;
    f.degradation_score = lidar_report.degradation_score;
    const auto lscore = truth.add_lidar(ev.lidar, ev.lidar_truth, lidar_report);
    f.n_lidar = lscore.n_points;
    f.n_lidar_removed = lscore.n_removed;
    f.n_radar_static = last_radar.n_static;
    f.n_radar_dynamic = last_radar.n_dynamic;
    f.n_radar_noise = last_radar.n_noise;
    f.ego_velocity_error = last_radar.ego_velocity_error.value_or(kNaN);
    f.T_odom_body = estimate->T_world_body;
    f.T_world_body_online = backend.fused(estimate->T_world_body);
    f.T_world_body_est = f.T_world_body_online;
    f.T_world_body_true = pose_of(sim.trajectory->at(f.t));
    frames.push_back(f);

    if (!opt.quiet && ev.t >= next_progress) {
      std::fprintf(stderr, "run %s: %5.1f / %.0f s simulated, mode %s\n", sc.name.c_str(), ev.t,
                   duration, f.mode == fusion::Mode::kLidar ? "lidar" : "radar");
      next_progress = ev.t + 10.0;
    }
  }

  if (outcome.interrupted) {
    mark_run_incomplete(dir, "the run was interrupted before it finished");
    return outcome;
  }

  // The final trajectory: the whole graph smoothed once more, so the fixes after an outage also
  // correct the poses inside it (the paper's graph keeps every keyframe). Without GPS factors the
  // graph is the odometry chain and nothing would move.
  fusion::GraphSolveSummary smoothing;
  double smoothing_ms = 0.0;
  if (opt.gps != fusion::GpsPolicy::kOff) {
    const auto ts = Clock::now();
    apply_smoothed_keyframes(backend.smoothed_keyframes(&smoothing), frames);
    smoothing_ms = ms_since(ts);
  }

  // The back end's verdict on every GNSS epoch, matched by stamp.
  const auto& reports = backend.gps_reports();
  std::size_t k = 0;
  for (auto& g : gps) {
    while (k < reports.size() && reports[k].t < g.t - 1e-9) ++k;
    if (k < reports.size() && std::abs(reports[k].t - g.t) < 1e-9) {
      g.lambda = reports[k].lambda;
      g.cls = fusion::to_string(reports[k].cls);
      g.weight = reports[k].weight;
    }
  }

  // Accuracy against the exact truth, as evo computes it (tools/eval).
  Trajectory ref, est;
  for (const auto& f : frames) {
    ref.push_back({f.t, f.T_world_body_true.translation(),
                   Eigen::Quaterniond(f.T_world_body_true.linear())});
    est.push_back({f.t, f.T_world_body_est.translation(),
                   Eigen::Quaterniond(f.T_world_body_est.linear())});
  }
  const Accuracy final_accuracy = accuracy(ref, est);
  const std::optional<double> ape = final_accuracy.ape, rpe = final_accuracy.rpe;
  const std::string ape_alignment = final_accuracy.alignment;
  const std::vector<double>& errors = final_accuracy.errors;
  // The online (causal) estimate's accuracy beside the final one.
  Trajectory online;
  for (const auto& f : frames)
    online.push_back({f.t, f.T_world_body_online.translation(),
                      Eigen::Quaterniond(f.T_world_body_online.linear())});
  const Accuracy online_accuracy = accuracy(ref, online);

  write_run_tables(dir, frames, errors, gps);
  if (opt.render) scene.write(dir / "scene_points.pcd");
  RunTiming timing{std::chrono::duration<double>(Clock::now() - wall0).count(), fusion_ms};
  outcome.metrics =
      run_metrics({sc.name, method_name(opt.method), gps_policy_name(opt.gps), sim.seed, duration},
                  frames, errors, ape, rpe, gps, degraded_scans, truth, timing,
                  opt.gps == fusion::GpsPolicy::kOff);
  const auto& c = odometry.counters();
  outcome.metrics["odometry"] = {{"imu_rejected", c.imu_rejected}, {"imu_gaps", c.imu_gaps},
                                 {"lidar_rejected", c.lidar_rejected},
                                 {"radar_rejected", c.radar_rejected},
                                 {"lidar_empty", c.lidar_empty}, {"radar_empty", c.radar_empty},
                                 {"nan_points", c.nan_points},
                                 {"doppler_rejected", c.doppler_rejected},
                                 {"doppler_readmitted", c.doppler_readmitted},
                                 {"filter_resets", c.filter_resets}};
  outcome.metrics["ape_alignment"] = ape_alignment;
  auto opt_json = [](const std::optional<double>& v) {
    return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  outcome.metrics["online"] = {{"ape_rmse_m", opt_json(online_accuracy.ape)},
                               {"rpe_rmse_m", opt_json(online_accuracy.rpe)}};
  outcome.metrics["smoothing"] = {{"free_keyframes", smoothing.free_keyframes},
                                  {"iterations", smoothing.iterations},
                                  {"initial_cost", smoothing.initial_cost},
                                  {"final_cost", smoothing.final_cost},
                                  {"ms", smoothing_ms}};
  // "gps" holds the fix figures (outputs.md); the policy is repeated under its own key.
  outcome.metrics["gps_policy"] = gps_policy_name(opt.gps);
  outcome.metrics["gps_thresholds"] = {{"t_min", bcfg.gate.t_min}, {"t_max", bcfg.gate.t_max}};
  finish_run_folder(dir, outcome.metrics);
  return outcome;
}

}  // namespace afrlio::tools
