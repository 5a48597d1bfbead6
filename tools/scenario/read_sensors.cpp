// sensors: lidar, radar, imu, gps (../shared/spec/scenario.md). Defaults are those of
// sensors/config.hpp; keys beyond the spec are documented inline.
#include "tools/scenario/sections.hpp"

namespace afrlio::tools {
namespace {

sensors::Mounting read_mounting(const YamlReader& r, sensors::Mounting m) {
  m.position = r.vec3_or("position", m.position);
  m.rpy_deg = r.vec3_or("rpy_deg", m.rpy_deg);
  return m;
}

sensors::LidarConfig read_lidar(const YamlReader& r) {
  // Extensions: enabled, min_range (m, default 1), smoke_extinction_scale (905 nm vs visible,
  // default 0.5), smoke_backscatter (default 0.0006, see sensors/lidar_echo.hpp).
  r.expect_keys({"enabled", "rate", "min_range", "max_range", "range_noise", "position", "rpy_deg",
                 "smoke_extinction_scale", "smoke_backscatter"});
  sensors::LidarConfig c;
  c.enabled = r.boolean_or("enabled", c.enabled);
  c.rate = r.in_range("rate", c.rate, 5.0, 20.0);
  c.min_range = r.non_negative("min_range", c.min_range);
  c.max_range = r.positive("max_range", c.max_range);
  if (c.max_range <= c.min_range) r.fail("max_range", "must be greater than min_range");
  c.range_noise = r.non_negative("range_noise", c.range_noise);
  c.smoke_extinction_scale = r.non_negative("smoke_extinction_scale", c.smoke_extinction_scale);
  c.smoke_backscatter = r.non_negative("smoke_backscatter", c.smoke_backscatter);
  c.mounting = read_mounting(r, c.mounting);
  return c;
}

sensors::RadarConfig read_radar(const YamlReader& r) {
  // Extensions: enabled, range_resolution (m, 0.25), azimuth_resolution_deg (1),
  // elevation_resolution_deg (2).
  r.expect_keys({"enabled", "rate", "max_range", "azimuth_fov_deg", "elevation_fov_deg",
                 "doppler_noise", "false_alarms", "position", "rpy_deg", "range_resolution",
                 "azimuth_resolution_deg", "elevation_resolution_deg"});
  sensors::RadarConfig c;
  c.enabled = r.boolean_or("enabled", c.enabled);
  c.rate = r.in_range("rate", c.rate, 1.0, 50.0);
  c.max_range = r.positive("max_range", c.max_range);
  c.azimuth_fov_deg = r.in_range("azimuth_fov_deg", c.azimuth_fov_deg, 1.0, 360.0);
  c.elevation_fov_deg = r.in_range("elevation_fov_deg", c.elevation_fov_deg, 1.0, 180.0);
  c.range_resolution = r.positive("range_resolution", c.range_resolution);
  c.azimuth_resolution_deg = r.positive("azimuth_resolution_deg", c.azimuth_resolution_deg);
  c.elevation_resolution_deg = r.positive("elevation_resolution_deg", c.elevation_resolution_deg);
  c.doppler_noise = r.non_negative("doppler_noise", c.doppler_noise);
  c.false_alarms = r.non_negative("false_alarms", c.false_alarms);
  c.mounting = read_mounting(r, c.mounting);
  return c;
}

sensors::ImuConfig read_imu(const YamlReader& r) {
  // Extensions: enabled, gyro_turn_on_bias (rad/s, 0), accel_turn_on_bias (m/s^2, 0),
  // gyro_range (rad/s, 8.7), accel_range (m/s^2, 160).
  r.expect_keys({"enabled", "rate", "gyro_noise_density", "accel_noise_density", "gyro_bias_walk",
                 "accel_bias_walk", "gyro_turn_on_bias", "accel_turn_on_bias", "gyro_range",
                 "accel_range"});
  sensors::ImuConfig c;
  c.enabled = r.boolean_or("enabled", c.enabled);
  c.rate = r.in_range("rate", c.rate, 10.0, 2000.0);
  c.gyro_noise_density = r.non_negative("gyro_noise_density", c.gyro_noise_density);
  c.accel_noise_density = r.non_negative("accel_noise_density", c.accel_noise_density);
  c.gyro_bias_walk = r.non_negative("gyro_bias_walk", c.gyro_bias_walk);
  c.accel_bias_walk = r.non_negative("accel_bias_walk", c.accel_bias_walk);
  c.gyro_turn_on_bias = r.non_negative("gyro_turn_on_bias", c.gyro_turn_on_bias);
  c.accel_turn_on_bias = r.non_negative("accel_turn_on_bias", c.accel_turn_on_bias);
  c.gyro_range = r.positive("gyro_range", c.gyro_range);
  c.accel_range = r.positive("accel_range", c.accel_range);
  return c;
}

sensors::GnssConfig read_gps(const YamlReader& r) {
  // Extensions: enabled, velocity_sigma (m/s, 0.1), rpy_deg (ignored by the physics: an
  // antenna has no orientation that matters here).
  r.expect_keys({"enabled", "rate", "horizontal_sigma", "vertical_sigma", "velocity_sigma",
                 "position", "rpy_deg"});
  sensors::GnssConfig c;
  c.enabled = r.boolean_or("enabled", c.enabled);
  c.rate = r.in_range("rate", c.rate, 0.1, 100.0);
  c.horizontal_sigma = r.positive("horizontal_sigma", c.horizontal_sigma);
  c.vertical_sigma = r.positive("vertical_sigma", c.vertical_sigma);
  c.velocity_sigma = r.positive("velocity_sigma", c.velocity_sigma);
  c.mounting = read_mounting(r, c.mounting);
  return c;
}

}  // namespace

sensors::SensorsConfig read_sensors(const YamlReader& s) {
  s.expect_keys({"lidar", "radar", "imu", "gps"});
  sensors::SensorsConfig c;
  if (s.has("lidar")) c.lidar = read_lidar(s.child("lidar"));
  if (s.has("radar")) c.radar = read_radar(s.child("radar"));
  if (s.has("imu")) c.imu = read_imu(s.child("imu"));
  if (s.has("gps")) c.gps = read_gps(s.child("gps"));
  return c;
}

}  // namespace afrlio::tools
