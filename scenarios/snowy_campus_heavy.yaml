# What it tests: the LiDAR precipitation filter (fusion/lidar_precipitation_filter.hpp) where it is
# needed. Without it the odometry breaks here (20 s, GPS off: APE 0.09 m against 0.003 m with it);
# with it LIO and AF-RLIO track as in clear weather. snowy_campus.yaml is the same loop at 0.1 mm/h.
name: snowy_campus_heavy
description: "R_A2 in moderate snow: the static campus loop of snowy_campus at 0.5 mm/h of water (3 mm flakes at 1 m/s, 150 flakes per m^3, visibility about 1.4 km): a quarter of the LiDAR points are flake returns within 16 m (median 6.5 m, intensity 0-2), the beam is barely attenuated, the radar is unaffected. Tests that the precipitation filter keeps LIO and AF-RLIO working and that no false switch to radar happens."
duration: 120
seed: 11
world:
  ground: {size: [400, 300]}     # centred on the origin: covers the loop (x -10..100, y 0..42 m) with 100 m to spare
  precipitation: {type: snow, rate_mm_h: 0.5, flake_diameter: 0.003, fall_speed: 1.0}
  boxes:
    - {center: [30, 25, 6], size: [40, 14, 12], reflectivity: 0.6}
    - {center: [30, -25, 5], size: [40, 14, 10], reflectivity: 0.5}
    - {center: [85, 25, 8], size: [24, 20, 16]}
    - {center: [85, -25, 4], size: [24, 18, 8], yaw_deg: 10}
    - {center: [60, 60, 7], size: [50, 12, 14]}
    - {center: [60, -60, 7], size: [50, 12, 14]}
    - {center: [120, 0, 5], size: [10, 40, 10]}
  cylinders:
    - {center: [10, 8, 2], radius: 0.3, height: 4}
    - {center: [20, 8, 2], radius: 0.3, height: 4}
    - {center: [40, 8, 2], radius: 0.3, height: 4}
    - {center: [60, 8, 2], radius: 0.3, height: 4}
    - {center: [10, -8, 3], radius: 0.5, height: 6}
    - {center: [50, -8, 3], radius: 0.5, height: 6}
    - {center: [100, 40, 3], radius: 0.5, height: 6}
    - {center: [100, -40, 3], radius: 0.5, height: 6}
  meshes:                      # the project's own OBJ meshes (assets/meshes)
    - {file: meshes/building.obj, position: [-30, 20, 0], yaw_deg: 90}
    - {file: meshes/car.obj, position: [70, 6, 0], yaw_deg: 0}
    - {file: meshes/car.obj, position: [76.5, 6, 0], yaw_deg: 0}
    - {file: meshes/pedestrian.obj, position: [45, -5, 0], yaw_deg: 30}
trajectory:
  waypoints: [[0, 0], [60, 0], [100, 0], [100, 40], [60, 42], [20, 40], [0, 40], [-10, 20], [0, 0]]
  speed: 2.0
