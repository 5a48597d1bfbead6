#pragma once
// 4D radar link budget, detection and measurement noise: the statistical model of anchors.md
// ("4D imaging radar", as in MATLAB's automotive radar model).
//
//   SNR = C * sigma / R^4, C fixed by a reference target (reference_rcs has reference_snr_db at
//     max_range).
//   A surface patch: sigma = sigma0(theta) * A, sigma0 = rcs_per_m2 * cos^n(theta), A the
//     footprint of one resolution cell, R^2 daz del / cos(theta), cut to the range resolution
//     (pulse-limited) where the beam meets the surface at a grazing angle.
//   Detection (Swerling I, square-law, threshold T = -ln P_FA in noise units): the received power
//     y = (1 + SNR) E, E ~ Exp(1), is detected when y > T, so P_D = P_FA^(1 / (1 + SNR)); the
//     radar reports the estimate y - 1 as the detection's SNR.
//   P_FA = false_alarms / (range cells * azimuth cells * elevation cells): the configured mean
//     number of false alarms per frame sets the CFAR threshold (with at least 0.01 per frame in
//     this formula, so that false_alarms = 0 removes the clutter without blinding the radar).
//   CFAR: the threshold is T times the mean power of the training cells around the cell under
//     test (cell averaging in range). A patch spread over n range cells (a surface at a grazing
//     angle: the ground, a street's facades far ahead) fills a fraction
//     g = min(1, (n - 1) / cfar_training_cells) of them with its own clutter, raising the
//     threshold to T (1 + g SNR): P_D = exp(-T (1 + g SNR) / (1 + SNR)), Swerling I for g = 0,
//     the clutter's own false-alarm rate for g = 1. Compact targets are not affected.
//   Noise per detection: sigma = res * sqrt(noise_k / SNR + bias^2), for range, azimuth and
//     elevation; Doppler: sqrt(doppler_resolution^2 noise_k / SNR + doppler_noise^2).
#include "sensors/config.hpp"

namespace afrlio::sensors {

struct RadarLinkBudget {
  double reference_rcs = 10.0;       // m^2, a car ...
  double reference_snr_db = 13.0;    // ... at max_range: P_D about 0.5 at the default P_FA
  double incidence_exponent = 2.0;   // n in sigma0 = rcs_per_m2 cos^n(theta) (>= 1)
  double min_range = 0.5;            // m, closer returns are blanked
  double cfar_training_cells = 16.0; // range cells averaged by the CA-CFAR (both sides)
  // Multipath ghost (two bounces off the specular wall, out and back along the mirrored path):
  // each bounce keeps the wall's Fresnel power reflectance |Gamma(theta)|^2 at the beam's incidence
  // theta, the mean of TE and TM (the polarisation is not modelled), for the complex relative
  // permittivity eps' - j eps'' below, times the rough-surface specular factor
  // exp(-(4 pi h cos(theta) / lambda)^2) of a wall of rms height h (Beckmann and Spizzichino
  // 1963; Ament 1953); multipath_loss_db is lost on top. Defaults: concrete at 77 GHz after
  // ITU-R P.2040-1 (eps' = 5.24, sigma = 0.0462 f^0.7822 S/m = 1.36 S/m, eps'' = sigma /
  // (2 pi f eps0) = 0.32) and h = 0.42 mm (lambda = 3.9 mm). Both bounces together: at 85 deg
  // incidence (grazing) 4 dB of Fresnel and 0.1 of roughness, at 60 deg 14 + 4 dB, at 30 deg
  // 16 + 12 dB: a wall seen at grazing incidence stays a good mirror, one seen near normal
  // incidence hardly is. h was calibrated in the real tunnel of tunnel_gnss.yaml to 12% ghosts
  // (tests/sensors_world; 0.3 mm gives 24%, 0.5 mm 3%); a flat 6 dB gave 31%.
  double multipath_loss_db = 0.0;
  bool fresnel_multipath = true;     // false: multipath_loss_db alone
  double wall_permittivity = 5.24;       // eps', relative
  double wall_permittivity_loss = 0.32;  // eps'' (>= 0)
  double wall_roughness = 0.42e-3;       // m, rms surface height h
  double wavelength = 3.9e-3;            // m, 77 GHz
  double noise_k = 0.5;              // sigma = res * sqrt(noise_k / SNR + bias^2)
  double range_bias = 0.05;          // high-SNR range sigma, fraction of the range resolution
  double angle_bias = 0.1;           // high-SNR angle sigma, fraction of the angle resolution
  double doppler_resolution = 0.1;   // m/s
  double max_doppler = 25.0;         // m/s, the unambiguous interval false alarms fall in
};

class RadarLinkModel {
 public:
  // Throws std::invalid_argument on a bad config or budget.
  RadarLinkModel(const RadarConfig& config, const RadarLinkBudget& budget);

  // Mean SNR of a point target of radar cross-section rcs (m^2) at range (m).
  double point_snr(double rcs, double range) const;
  // Cross-section of the surface patch one resolution cell illuminates: cos_incidence between
  // the beam and the surface normal, in_plane_width the beam width (rad) in the plane of
  // incidence (azimuth resolution for a vertical wall, elevation resolution for the ground).
  double patch_rcs(double rcs_per_m2, double cos_incidence, double range,
                   double in_plane_width) const;
  // Range cells the same patch spreads over (R w tan(theta) / dr, at least 1).
  double range_spread(double cos_incidence, double range, double in_plane_width) const;
  // Power kept by one specular bounce at cos_incidence: the mean of |Gamma_TE|^2 and
  // |Gamma_TM|^2 (Fresnel) times the roughness factor, or 1 when fresnel_multipath is off.
  double bounce_reflectance(double cos_incidence) const;
  // Linear power factor of a ghost whose beam met the wall at cos_incidence: two bounces and
  // multipath_loss_db.
  double multipath_gain(double cos_incidence) const;
  // Fraction g of the CFAR training cells the patch's own clutter fills.
  double cfar_clutter_fraction(double range_spread) const;

  double false_alarm_probability() const { return p_fa_; }
  double threshold() const { return threshold_; }  // T = -ln P_FA
  // Swerling I behind the CA-CFAR: exp(-T (1 + g SNR) / (1 + SNR)).
  double detection_probability(double snr, double clutter_fraction = 0.0) const;
  double range_sigma(double snr) const;
  double azimuth_sigma(double snr) const;    // rad
  double elevation_sigma(double snr) const;  // rad
  double doppler_sigma(double snr) const;

  int range_cells() const { return range_cells_; }
  int azimuth_cells() const { return azimuth_cells_; }
  int elevation_cells() const { return elevation_cells_; }
  double azimuth_resolution() const { return az_res_; }    // rad
  double elevation_resolution() const { return el_res_; }  // rad
  const RadarConfig& config() const { return config_; }
  const RadarLinkBudget& budget() const { return budget_; }

 private:
  RadarConfig config_;
  RadarLinkBudget budget_;
  double az_res_, el_res_;
  int range_cells_, azimuth_cells_, elevation_cells_;
  double snr_constant_;  // C
  double p_fa_, threshold_;
};

}  // namespace afrlio::sensors
