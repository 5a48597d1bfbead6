#pragma once
// The colours of every rendered image, named by what they mean. Tests look pixels up by these
// exact values, so each colour that carries data is used for nothing else in its image.
#include "tools/render/image.hpp"

namespace afrlio::tools::palette {

// Trajectories.
inline constexpr Rgb kGroundTruth{20, 20, 20};          // drawn wide, under the estimate
inline constexpr Rgb kEstimateLidar{31, 119, 180};      // estimate while in LiDAR mode
inline constexpr Rgb kEstimateRadar{255, 127, 14};      // estimate while in radar mode
inline constexpr Rgb kOdometry{148, 103, 189};          // front-end estimate (before the graph)

// GNSS fixes by class (the paper's Normal / Uncertain / Abnormal), and a rejected fix's mark.
inline constexpr Rgb kGpsNormal{44, 160, 44};
inline constexpr Rgb kGpsUncertain{232, 190, 0};
inline constexpr Rgb kGpsAbnormal{214, 39, 40};
inline constexpr Rgb kGpsUnused{150, 150, 150};         // class "none": no policy looked at it
inline constexpr Rgb kGpsRejectedMark{90, 0, 0};

// The world seen from above.
inline constexpr Rgb kBackground{255, 255, 255};
inline constexpr Rgb kOffWorld{214, 214, 214};          // beyond the ground's extent
inline constexpr Rgb kGround{247, 245, 238};
inline constexpr Rgb kGrid{226, 223, 212};
inline constexpr Rgb kBuilding{160, 164, 170};
inline constexpr Rgb kBuildingEdge{96, 100, 108};
inline constexpr Rgb kPole{70, 110, 80};
inline constexpr Rgb kTunnelWall{120, 86, 50};
inline constexpr Rgb kTunnelRoof{196, 160, 112};        // drawn translucent over the road
inline constexpr Rgb kSmoke{110, 100, 130};             // alpha from the extinction
inline constexpr Rgb kActorPath{0, 150, 150};
inline constexpr Rgb kText{25, 25, 25};
inline constexpr Rgb kMutedText{95, 95, 95};
inline constexpr Rgb kFrame{60, 60, 60};

// Point labels in scene.png (scene_points.pcd: 0 LiDAR static, 1 LiDAR dynamic, 2 LiDAR smoke,
// 3 radar).
inline constexpr Rgb kLidarStaticLow{70, 90, 120};      // static points shade with height
inline constexpr Rgb kLidarStaticHigh{200, 210, 225};
inline constexpr Rgb kLidarDynamic{220, 0, 200};
inline constexpr Rgb kLidarSmoke{250, 220, 60};
inline constexpr Rgb kRadar{230, 30, 30};

// Timeline bands.
inline constexpr Rgb kDegradedBand{120, 120, 120};      // simulator's degraded LiDAR intervals
inline constexpr Rgb kError{20, 20, 20};
inline constexpr Rgb kThresholdMin{232, 190, 0};
inline constexpr Rgb kThresholdMax{214, 39, 40};

}  // namespace afrlio::tools::palette
