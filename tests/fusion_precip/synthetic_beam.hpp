#pragma once
// One return of a synthetic VLP-16-like scan (the filter's test and benchmark): the point at
// `range` along the beam of elevation `el` and azimuth `az` (rad, sensor frame), with its ring,
// intensity and the time of its firing (55.296 us apart, the VLP-16's firing cycle).
#include <cmath>
#include <cstdint>

#include "sensors/measurements.hpp"

namespace afrlio::precip_test {

inline constexpr double kFiringPeriod = 55.296e-6;  // s between firings

inline sensors::LidarPoint beam_return(double range, double el, double az, int ring, int firing,
                                       float intensity) {
  sensors::LidarPoint p;
  p.x = static_cast<float>(range * std::cos(el) * std::cos(az));
  p.y = static_cast<float>(range * std::cos(el) * std::sin(az));
  p.z = static_cast<float>(range * std::sin(el));
  p.intensity = intensity;
  p.ring = static_cast<std::uint16_t>(ring);
  p.time = static_cast<float>(kFiringPeriod * firing);
  return p;
}

}  // namespace afrlio::precip_test
