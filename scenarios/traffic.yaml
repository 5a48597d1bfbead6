name: traffic
description: "U_D0 in spirit: a street with cars passing in both directions and oncoming traffic. Tests removal of large dynamic objects and the odometry's robustness to them."
duration: 60
seed: 13
world:
  ground: {size: [620, 220]}     # centred on the origin: covers the road and every car (x -40..200 m) with 100 m to spare
  boxes:
    - {center: [40, 16, 8], size: [60, 10, 16]}
    - {center: [120, 16, 10], size: [70, 10, 20]}
    - {center: [50, -16, 6], size: [70, 10, 12]}
    - {center: [130, -16, 9], size: [60, 10, 18]}
  actors:
    - {shape: box, size: [4.5, 1.8, 1.5], waypoints: [[-20, -3.5], [200, -3.5]], speed: 8.0}
    - {shape: box, size: [4.5, 1.8, 1.5], waypoints: [[200, 3.5], [-20, 3.5]], speed: 7.0}
    - {shape: box, size: [4.5, 1.8, 1.6], waypoints: [[150, 3.5], [-20, 3.5]], speed: 9.0, start_time: 10}
    - {shape: box, size: [10, 2.5, 3.0], waypoints: [[-40, -3.5], [200, -3.5]], speed: 6.0, start_time: 5}
trajectory:
  waypoints: [[0, 0], [80, 0], [160, 0]]
  speed: 3.0
