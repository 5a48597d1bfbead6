name: demo
description: "A short loop past buildings and a pedestrian, through smoke and a tunnel: every capability in under a minute."
duration: 60
seed: 1

world:
  ground: {size: [540, 260]}     # centred on the origin: covers the path (x -10..170, y -25..0 m) with 100 m to spare
  boxes:
    - {center: [20, 12, 4], size: [16, 8, 8], reflectivity: 0.6}
    - {center: [45, -12, 5], size: [12, 10, 10], yaw_deg: 15}
    - {center: [150, 14, 6], size: [30, 10, 12]}
    - {center: [150, -14, 6], size: [30, 10, 12]}
  cylinders:
    - {center: [30, -5, 2], radius: 0.3, height: 4}
    - {center: [60, 5, 2], radius: 0.3, height: 4}
  tunnels:
    - {from: [85, 0], to: [125, 0], width: 8, height: 5}
  smoke:
    - {center: [60, 0, 3], size: [20, 20, 6], extinction: 0.4, start: 5}
  actors:
    - {shape: box, size: [0.6, 0.6, 1.8], waypoints: [[15, 4], [35, 4]], speed: 1.4, loop: true}

trajectory:
  # A bend at the start: a straight path would leave the APE alignment (SE(3) Umeyama)
  # undetermined about its line, as evo refuses it.
  waypoints: [[-10, -25], [0, 0], [40, 0], [70, 0], [130, 0], [170, 0]]
  speed: 3.0
