name: mixed_dynamic
description: "U_F0 in spirit: a campus street shared by pedestrians and cars, with a turn. Tests dynamic-point removal with mixed actors and turning motion."
duration: 80
seed: 14
world:
  ground: {size: [420, 420]}     # centred on the origin: covers the path and every actor (x -20..100, y -20..100 m) with 100 m to spare
  boxes:
    - {center: [30, 14, 6], size: [40, 8, 12]}
    - {center: [30, -14, 6], size: [40, 8, 12]}
    - {center: [80, 40, 7], size: [14, 40, 14]}
    - {center: [62, 60, 5], size: [10, 30, 10]}
  cylinders:
    - {center: [60, -6, 2], radius: 0.3, height: 4}
  actors:
    - {shape: cylinder, size: [0.5, 0.5, 1.75], waypoints: [[10, -8], [10, 8]], speed: 1.3, loop: true}
    - {shape: cylinder, size: [0.5, 0.5, 1.70], waypoints: [[40, 8], [40, -8]], speed: 1.1, loop: true}
    - {shape: box, size: [4.5, 1.8, 1.5], waypoints: [[100, -3], [-20, -3]], speed: 6.0}
    - {shape: box, size: [4.5, 1.8, 1.5], waypoints: [[66, -20], [66, 100]], speed: 5.0, start_time: 15}
trajectory:
  waypoints: [[0, 0], [60, 0], [70, 10], [70, 60]]
  speed: 2.5
