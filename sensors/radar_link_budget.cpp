#include "sensors/radar_link_budget.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace afrlio::sensors {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

bool positive(double x) { return std::isfinite(x) && x > 0.0; }
bool non_negative(double x) { return std::isfinite(x) && x >= 0.0; }

int cells(double extent, double resolution) {
  return std::max(1, static_cast<int>(std::lround(extent / resolution)));
}

}  // namespace

RadarLinkModel::RadarLinkModel(const RadarConfig& c, const RadarLinkBudget& b)
    : config_(c), budget_(b) {
  require(positive(c.rate) && c.rate <= 100.0,
          "radar rate must be in (0, 100] Hz, got " + std::to_string(c.rate));
  require(positive(b.min_range), "radar min_range must be positive, got " +
                                     std::to_string(b.min_range));
  require(std::isfinite(c.max_range) && c.max_range > b.min_range && c.max_range <= 2000.0,
          "radar max_range must be in (" + std::to_string(b.min_range) + ", 2000] m, got " +
              std::to_string(c.max_range));
  require(positive(c.azimuth_fov_deg) && c.azimuth_fov_deg <= 360.0,
          "radar azimuth_fov_deg must be in (0, 360], got " + std::to_string(c.azimuth_fov_deg));
  require(positive(c.elevation_fov_deg) && c.elevation_fov_deg < 180.0,
          "radar elevation_fov_deg must be in (0, 180), got " +
              std::to_string(c.elevation_fov_deg));
  require(positive(c.range_resolution) && c.range_resolution < c.max_range,
          "radar range_resolution must be in (0, max_range), got " +
              std::to_string(c.range_resolution));
  require(positive(c.azimuth_resolution_deg) && c.azimuth_resolution_deg <= c.azimuth_fov_deg,
          "radar azimuth_resolution_deg must be in (0, azimuth_fov_deg], got " +
              std::to_string(c.azimuth_resolution_deg));
  require(positive(c.elevation_resolution_deg) &&
              c.elevation_resolution_deg <= c.elevation_fov_deg,
          "radar elevation_resolution_deg must be in (0, elevation_fov_deg], got " +
              std::to_string(c.elevation_resolution_deg));
  require(non_negative(c.doppler_noise), "radar doppler_noise must be >= 0, got " +
                                             std::to_string(c.doppler_noise));
  require(non_negative(c.false_alarms) && c.false_alarms <= 1e4,
          "radar false_alarms must be in [0, 10000] per frame, got " +
              std::to_string(c.false_alarms));
  require(positive(b.reference_rcs), "radar reference_rcs must be positive, got " +
                                         std::to_string(b.reference_rcs));
  require(std::isfinite(b.reference_snr_db), "radar reference_snr_db must be finite");
  require(std::isfinite(b.incidence_exponent) && b.incidence_exponent >= 1.0,
          "radar incidence_exponent must be >= 1, got " + std::to_string(b.incidence_exponent));
  require(non_negative(b.multipath_loss_db), "radar multipath_loss_db must be >= 0, got " +
                                                 std::to_string(b.multipath_loss_db));
  require(std::isfinite(b.wall_permittivity) && b.wall_permittivity >= 1.0 &&
              non_negative(b.wall_permittivity_loss),
          "radar wall permittivity must be >= 1 with a loss >= 0, got " +
              std::to_string(b.wall_permittivity) + " - j " +
              std::to_string(b.wall_permittivity_loss));
  require(non_negative(b.wall_roughness) && positive(b.wavelength),
          "radar wall_roughness must be >= 0 and wavelength positive, got " +
              std::to_string(b.wall_roughness) + " and " + std::to_string(b.wavelength));
  require(positive(b.cfar_training_cells), "radar cfar_training_cells must be positive, got " +
                                               std::to_string(b.cfar_training_cells));
  require(positive(b.noise_k) && non_negative(b.range_bias) && non_negative(b.angle_bias) &&
              positive(b.doppler_resolution) && positive(b.max_doppler),
          "radar noise parameters must be positive (noise_k, doppler_resolution, max_doppler) "
          "and non-negative (biases)");

  az_res_ = c.azimuth_resolution_deg * kDeg;
  el_res_ = c.elevation_resolution_deg * kDeg;
  azimuth_cells_ = cells(c.azimuth_fov_deg, c.azimuth_resolution_deg);
  elevation_cells_ = cells(c.elevation_fov_deg, c.elevation_resolution_deg);
  range_cells_ = cells(c.max_range, c.range_resolution);
  require(static_cast<double>(azimuth_cells_) * elevation_cells_ <= 1e6 && azimuth_cells_ < 4096 &&
              elevation_cells_ < 4096,
          "radar field of view over resolution gives too many beams (at most 1e6, 4095 a side): " +
              std::to_string(azimuth_cells_) + " x " + std::to_string(elevation_cells_));
  require(range_cells_ < (1 << 20), "radar max_range over range_resolution gives " +
                                        std::to_string(range_cells_) + " range cells (at most 2^20)");

  const double r2 = c.max_range * c.max_range;
  snr_constant_ = std::pow(10.0, b.reference_snr_db / 10.0) * r2 * r2 / b.reference_rcs;
  const double n_cells =
      static_cast<double>(range_cells_) * azimuth_cells_ * static_cast<double>(elevation_cells_);
  p_fa_ = std::clamp(std::max(c.false_alarms, 0.01) / n_cells, 1e-15, 0.5);
  threshold_ = -std::log(p_fa_);
}

double RadarLinkModel::point_snr(double rcs, double range) const {
  if (!(range > 0.0)) return 0.0;
  const double r2 = range * range;
  return snr_constant_ * rcs / (r2 * r2);
}

double RadarLinkModel::patch_rcs(double rcs_per_m2, double cos_incidence, double range,
                                 double in_plane_width) const {
  const double c = std::clamp(cos_incidence, 0.0, 1.0);
  if (c <= 0.0 || !(range > 0.0)) return 0.0;
  const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
  // Footprint R^2 daz del / cos, cut to the range resolution along the plane of incidence:
  // the beam covers R w / cos of the surface there, a range cell dr / sin of it.
  double fraction = 1.0;
  if (s > 0.0 && in_plane_width > 0.0) {
    fraction = std::min(1.0, config_.range_resolution * c / (range * in_plane_width * s));
  }
  const double sigma0_over_cos = rcs_per_m2 * std::pow(c, budget_.incidence_exponent - 1.0);
  return sigma0_over_cos * range * range * az_res_ * el_res_ * fraction;
}

double RadarLinkModel::range_spread(double cos_incidence, double range,
                                    double in_plane_width) const {
  const double c = std::clamp(cos_incidence, 0.0, 1.0);
  if (c <= 0.0) return std::numeric_limits<double>::infinity();
  const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
  return std::max(1.0, range * in_plane_width * s / (config_.range_resolution * c));
}

double RadarLinkModel::bounce_reflectance(double cos_incidence) const {
  if (!budget_.fresnel_multipath) return 1.0;
  const double c = std::clamp(std::abs(cos_incidence), 0.0, 1.0);
  const std::complex<double> eps(budget_.wall_permittivity, -budget_.wall_permittivity_loss);
  const std::complex<double> root = std::sqrt(eps - (1.0 - c * c));
  const std::complex<double> te = (c - root) / (c + root);
  const std::complex<double> tm = (eps * c - root) / (eps * c + root);
  const double k = 4.0 * std::numbers::pi * budget_.wall_roughness * c / budget_.wavelength;
  return 0.5 * (std::norm(te) + std::norm(tm)) * std::exp(-k * k);
}

double RadarLinkModel::multipath_gain(double cos_incidence) const {
  const double r = bounce_reflectance(cos_incidence);
  return r * r * std::pow(10.0, -budget_.multipath_loss_db / 10.0);
}

double RadarLinkModel::cfar_clutter_fraction(double range_spread) const {
  return std::clamp((range_spread - 1.0) / budget_.cfar_training_cells, 0.0, 1.0);
}

double RadarLinkModel::detection_probability(double snr, double clutter_fraction) const {
  const double s = std::max(snr, 0.0);
  return std::exp(-threshold_ * (1.0 + clutter_fraction * s) / (1.0 + s));
}

double RadarLinkModel::range_sigma(double snr) const {
  const double b = budget_.range_bias;
  return config_.range_resolution * std::sqrt(budget_.noise_k / std::max(snr, 1e-6) + b * b);
}

double RadarLinkModel::azimuth_sigma(double snr) const {
  const double b = budget_.angle_bias;
  return az_res_ * std::sqrt(budget_.noise_k / std::max(snr, 1e-6) + b * b);
}

double RadarLinkModel::elevation_sigma(double snr) const {
  const double b = budget_.angle_bias;
  return el_res_ * std::sqrt(budget_.noise_k / std::max(snr, 1e-6) + b * b);
}

double RadarLinkModel::doppler_sigma(double snr) const {
  const double res = budget_.doppler_resolution;
  const double floor = config_.doppler_noise;
  return std::sqrt(res * res * budget_.noise_k / std::max(snr, 1e-6) + floor * floor);
}

}  // namespace afrlio::sensors
