name: highway_tunnel
description: "81R in spirit: a fast highway drive with gentle curves and a 300 m tunnel with lamps. Tests long-distance drift, the tunnel switch and GPS re-acquisition at speed."
duration: 90
seed: 16
world:
  ground: {size: [2400, 400]}     # centred on the origin: covers the road to x = 1100 m
  boxes:
    - {center: [200, 25, 3], size: [100, 4, 6]}
    - {center: [200, -25, 3], size: [100, 4, 6]}
    - {center: [1000, 30, 4], size: [120, 4, 8]}
  cylinders:
    - {center: [100, 12, 4], radius: 0.25, height: 8}
    - {center: [300, 12, 4], radius: 0.25, height: 8}
    - {center: [900, -12, 4], radius: 0.25, height: 8}
  tunnels:
    - {from: [450, 0], to: [750, 0], width: 12, height: 7, feature: lamps, feature_spacing: 25}
trajectory:
  waypoints: [[0, 0], [300, 0], [450, 0], [750, 0], [900, 20], [1100, 60]]
  speed: 15.0
  max_accel: 2.5
  max_lateral_accel: 2.0
