name: tunnel_gnss_long
description: "U_B0 at length: a car at 15 m/s through a 1200 m plain tunnel (80 s without GNSS), multipath outliers at both portals from the portal walls and tall buildings. The radar-inertial odometry drifts in the tunnel (its pitch, coupled to the accelerometer bias); the fixes after the exit must correct it. Tests the GPS policies where the GPS matters: Threshold-GPS locks out after the tunnel, Constant-GPS takes the portal outliers, Adaptive-GPS corrects the drift (issue 7's gates)."
duration: 130
seed: 15
world:
  ground: {size: [4200, 200]}     # centred on the origin: covers the road to x = 1850 m
  boxes:
    - {center: [180, 14, 12], size: [30, 8, 24]}
    - {center: [180, -14, 12], size: [30, 8, 24]}
    - {center: [1420, 14, 12], size: [30, 8, 24]}
    - {center: [1420, -14, 12], size: [30, 8, 24]}
    - {center: [40, 20, 5], size: [30, 10, 10]}
    - {center: [1700, -20, 6], size: [40, 10, 12]}
  tunnels:
    - {from: [200, 0], to: [1400, 0], width: 10, height: 6}
trajectory:
  waypoints: [[0, 0], [200, 0], [1400, 0], [1850, 0]]
  speed: 15.0
  max_accel: 2.0
sensors:
  gps: {rate: 5, horizontal_sigma: 0.5, vertical_sigma: 1.0}
