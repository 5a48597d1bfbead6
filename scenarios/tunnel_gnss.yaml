name: tunnel_gnss
description: "U_B0 in spirit: a car at 12 m/s through a 400 m plain tunnel; GNSS lost inside, multipath outliers at the portals from the portal walls and tall buildings. Tests GPS gating (Adaptive < Threshold < Constant) and radar-inertial odometry in a featureless tunnel."
duration: 75
seed: 15
world:
  ground: {size: [1800, 200]}     # centred on the origin: covers the road to x = 760 m
  boxes:
    - {center: [130, 14, 12], size: [30, 8, 24]}
    - {center: [130, -14, 12], size: [30, 8, 24]}
    - {center: [570, 14, 12], size: [30, 8, 24]}
    - {center: [570, -14, 12], size: [30, 8, 24]}
    - {center: [40, 20, 5], size: [30, 10, 10]}
    - {center: [700, -20, 6], size: [40, 10, 12]}
  tunnels:
    - {from: [150, 0], to: [550, 0], width: 10, height: 6}
trajectory:
  waypoints: [[0, 0], [150, 0], [550, 0], [760, 0]]
  speed: 12.0
  max_accel: 2.0
sensors:
  gps: {rate: 5, horizontal_sigma: 0.5, vertical_sigma: 1.0}
