name: crowd
description: "U_C0 in spirit: a plaza with pedestrians crossing in front of the robot. Tests radar dynamic/static segmentation and radar-assisted removal of moving LiDAR points."
duration: 60
seed: 12
world:
  ground: {size: [300, 240]}     # centred on the origin: covers the path and the crowd (x 0..50, y -10..10 m) with 100 m to spare
  boxes:
    - {center: [25, 18, 5], size: [50, 8, 10]}
    - {center: [25, -18, 5], size: [50, 8, 10]}
    - {center: [60, 0, 6], size: [8, 30, 12]}
  cylinders:
    - {center: [15, 6, 2], radius: 0.3, height: 4}
    - {center: [35, -6, 2], radius: 0.3, height: 4}
  actors:
    - {shape: cylinder, size: [0.5, 0.5, 1.75], waypoints: [[8, -10], [8, 10]], speed: 1.3, loop: true}
    - {shape: cylinder, size: [0.5, 0.5, 1.70], waypoints: [[14, 10], [14, -10]], speed: 1.1, loop: true}
    - {shape: cylinder, size: [0.5, 0.5, 1.80], waypoints: [[20, -9], [26, 9]], speed: 1.5, loop: true}
    - {shape: cylinder, size: [0.5, 0.5, 1.65], waypoints: [[30, 9], [34, -9]], speed: 1.2, loop: true}
    - {shape: cylinder, size: [0.5, 0.5, 1.75], waypoints: [[40, -10], [40, 10]], speed: 1.4, loop: true}
    - {shape: cylinder, size: [0.5, 0.5, 1.70], waypoints: [[5, 3], [45, 3]], speed: 1.6, loop: true}
    - {shape: box, size: [0.6, 0.6, 1.8], waypoints: [[45, -3], [5, -3]], speed: 1.2, loop: true}
trajectory:
  waypoints: [[0, 0], [25, 0], [50, 0]]
  speed: 1.5
