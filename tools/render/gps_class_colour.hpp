#pragma once
// The colour of a GNSS fix's class (the paper's Normal / Uncertain / Abnormal; "none" when no
// policy looked at it), the same in trajectory.png and timeline.png.
#include "tools/render/image.hpp"
#include "tools/render/palette.hpp"
#include "tools/render/run_data.hpp"

namespace afrlio::tools {

inline Rgba gps_class_colour(GpsClass c) {
  switch (c) {
    case GpsClass::kNormal: return palette::kGpsNormal;
    case GpsClass::kUncertain: return palette::kGpsUncertain;
    case GpsClass::kAbnormal: return palette::kGpsAbnormal;
    case GpsClass::kNone: return palette::kGpsUnused;
  }
  return palette::kGpsUnused;
}

}  // namespace afrlio::tools
