name: smoke_field
description: "The paper's smoke experiment: a Jackal at 2 m/s with a VLP-16 and a forward 4D radar crosses a dense smoke field between buildings. Tests the LiDAR degradation switch (LIO fails, RIO and AF-RLIO survive, AF-RLIO best)."
duration: 80
seed: 17
world:
  ground: {size: [500, 200]}     # centred on the origin: covers the path (x 0..150 m) with 100 m to spare
  boxes:
    - {center: [20, 15, 4], size: [30, 8, 8]}
    - {center: [20, -15, 4], size: [30, 8, 8]}
    - {center: [75, 16, 5], size: [40, 8, 10]}
    - {center: [75, -16, 5], size: [40, 8, 10]}
    - {center: [135, 15, 4], size: [30, 8, 8]}
    - {center: [135, -15, 4], size: [30, 8, 8]}
  cylinders:
    - {center: [60, 5, 1.5], radius: 0.4, height: 3}
    - {center: [90, -5, 1.5], radius: 0.4, height: 3}
  smoke:
    - {center: [75, 0, 4], size: [50, 40, 8], extinction: 0.6, start: 0}
trajectory:
  waypoints: [[0, 0], [150, 0]]
  speed: 2.0
