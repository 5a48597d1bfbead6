#pragma once
// 4D imaging radar model: one beam per resolution cell of the field of view (its direction drawn
// uniformly inside the cell every frame), SNR-driven Swerling I detection, noise that grows as
// SNR falls, a CA-CFAR that suppresses range-spread clutter (ground, grazing walls), Doppler from
// the relative velocity, Poisson false alarms, first-order multipath
// ghosts off specular surfaces, and no effect from smoke (radar_link_budget.hpp has the physics).
//
// Frames: radar x forward (boresight), y left, z up; azimuth atan2(y, x), elevation asin(z / r).
// Doppler (anchors.md): v_r = (v_target - v_radar) . u, u the unit line of sight from the radar,
// v_radar = v_body + R_world_body (w_body x p_body_radar), the radar's own velocity in the world.
// Ghost (mirror image about the specular plane, normal n): a beam that hits a specular surface at
// range r1 continues along the mirrored direction; if it meets a target after r2 more, the radar
// sees the target's mirror image along the original beam at range r1 + r2, with the target's SNR
// at that path length times the two bounces' Fresnel reflectance and less multipath_loss_db
// (RadarLinkModel::multipath_gain), and the image's Doppler
// ((I - 2 n n^T) v_target - v_radar) . u_beam.
// Detections of one resolution cell (range, Doppler, azimuth, elevation) merge: the strongest
// wins; the angle estimator keeps local maxima only (a detection next to a stronger one in the
// same range-Doppler cell is dropped), which is what keeps real 4D radar clouds sparse.
// Output points are ordered by cell (range, Doppler, azimuth, elevation), whatever their origin.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "sensors/config.hpp"
#include "sensors/labels.hpp"
#include "sensors/measurements.hpp"
#include "sensors/radar_link_budget.hpp"
#include "sensors/ray.hpp"
#include "sensors/rng.hpp"
#include "sensors/truth.hpp"

namespace afrlio::sensors {

class RadarModel {
 public:
  // Throws std::invalid_argument on a bad config. `rng` must outlive the model.
  RadarModel(const RadarConfig& config, Rng& rng, const RadarLinkBudget& budget = {});

  // One frame at time t, every beam cast from the radar pose at t (two cast() calls: the beams,
  // then the mirrored rays of the beams that hit a specular surface).
  RadarScan scan(double t, const MotionSource& motion, const Eigen::Isometry3d& T_body_radar,
                 const RayCaster& world, RadarScanTruth* truth = nullptr);

  const RadarLinkModel& link() const { return link_; }
  std::size_t beams() const { return rays_.size(); }

 private:
  struct Candidate {
    double range = 0.0, azimuth = 0.0, elevation = 0.0;  // noise-free, radar frame
    double doppler = 0.0;                                // noise-free
    double snr = 0.0;                                    // estimated (linear)
    std::uint64_t cell = 0;
    std::int32_t body = -1;
    RadarLabel label = RadarLabel::kStatic;
  };

  void add_if_detected(Candidate c, double mean_snr, double clutter_fraction);
  std::uint64_t cell_of(double range, double doppler, double azimuth, double elevation) const;
  double in_plane_width(const Eigen::Vector3d& normal_radar, double azimuth,
                        double elevation) const;

  RadarConfig config_;
  Rng& rng_;
  RadarLinkModel link_;
  double half_az_, half_el_;
  std::vector<Ray> rays_;
  std::vector<RayHit> hits_;
  std::vector<Ray> mirror_rays_;
  std::vector<RayHit> mirror_hits_;
  std::vector<int> mirror_source_;  // beam index of each mirrored ray
  std::vector<Candidate> candidates_;
  std::vector<std::uint8_t> keep_;
};

}  // namespace afrlio::sensors
