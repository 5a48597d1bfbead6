name: indoor_outdoor
description: "An indoor-outdoor transition: out of a hall through a door-like portal, along a courtyard and back in. Tests GNSS loss and recovery indoors and smooth mode handling in confined space."
duration: 90
seed: 18
world:
  ground: {size: [400, 240]}     # centred on the origin: covers the path (x 0..100, y 0..20 m) with 100 m to spare
  boxes:
    - {center: [20, 10, 5], size: [60, 1, 10]}
    - {center: [20, -10, 5], size: [60, 1, 10]}
    - {center: [20, 0, 10.5], size: [60, 21, 1]}
    - {center: [-10, 0, 5], size: [1, 21, 10]}
    - {center: [80, 30, 6], size: [30, 10, 12]}
    - {center: [80, -30, 6], size: [30, 10, 12]}
    - {center: [10, 5, 1], size: [2, 1, 2]}
    - {center: [30, -5, 1], size: [3, 1.5, 2]}
trajectory:
  waypoints: [[0, 0], [45, 0], [90, 0], [100, 15], [90, 20], [60, 20]]
  speed: 1.8
