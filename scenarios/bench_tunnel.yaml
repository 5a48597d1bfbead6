name: bench_tunnel
description: "Ray-casting benchmark: a 200 m plain concrete tunnel with portal facades, buildings and parked cars near the portals, a car driving through. Used by `afrlio bench rays`."
duration: 90
seed: 3

world:
  ground: {size: [900, 220]}     # centred on the origin: covers the road (x 0..350, y 0..10 m) with 100 m to spare
  tunnels:
    - {from: [100, 0], to: [300, 0], width: 10, height: 6}
  meshes:
    - {file: meshes/portal.obj, position: [100, 0, 0], yaw_deg: 0}
    - {file: meshes/portal.obj, position: [300, 0, 0], yaw_deg: 180}
    - {file: meshes/building.obj, position: [40, 25, 0], yaw_deg: 90}
    - {file: meshes/building.obj, position: [360, -25, 0], yaw_deg: 0}
    - {file: meshes/car.obj, position: [60, 7, 0], yaw_deg: 0}
    - {file: meshes/car.obj, position: [66, 7, 0], yaw_deg: 0}
    - {file: meshes/car.obj, position: [330, -7, 0], yaw_deg: 180}
    - {file: meshes/pedestrian.obj, position: [70, -6, 0], yaw_deg: 45}
  boxes:
    - {center: [20, -20, 4], size: [16, 8, 8], reflectivity: 0.6}
    - {center: [380, 20, 5], size: [12, 10, 10], yaw_deg: 15}
  cylinders:
    - {center: [90, 8, 3], radius: 0.15, height: 6}
    - {center: [90, -8, 3], radius: 0.15, height: 6}
    - {center: [310, 8, 3], radius: 0.15, height: 6}
    - {center: [310, -8, 3], radius: 0.15, height: 6}
  actors:
    - {shape: box, size: [4.5, 1.8, 1.5], waypoints: [[60, -2.5], [340, -2.5]], speed: 8, loop: true}
    - {shape: cylinder, size: [0.5, 0.5, 1.75], waypoints: [[75, -6], [75, 6]], speed: 1.2, loop: true}

trajectory:
  waypoints: [[0, 0], [80, 0], [320, 0], [350, 10]]
  speed: 5.0
