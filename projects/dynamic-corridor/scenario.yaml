# dynamic-corridor: two 60 m corridors joined at a corner, as in the VACF paper
# (Kang & Lee, Sec. 4.1: "two long corridor segments with few features",
# "long corridor sections of about 60 m"). Corridor 1 runs along +x, corridor
# 2 along +y; the walls have a few door recesses and nothing else.
# map.yaml/map.pgm beside this file are rasterized from these walls by
# tests/sim/presets_test.cpp (RegenerateBundledMaps).
scenario:
  name: dynamic-corridor
  seed: 11
  duration: 125
  ground_truth_rate: 100
world:
  resolution: 0.05
  margin: 1.0
  appearance: textured
  walls:
    - {points: [[0, 0], [10, 0], [10, -0.3], [11, -0.3], [11, 0], [25, 0], [25, -0.3], [26, -0.3], [26, 0], [40, 0], [40, -0.3], [41, -0.3], [41, 0], [62.4, 0], [62.4, 12], [62.7, 12], [62.7, 13], [62.4, 13], [62.4, 28], [62.7, 28], [62.7, 29], [62.4, 29], [62.4, 44], [62.7, 44], [62.7, 45], [62.4, 45], [62.4, 62.4], [60, 62.4]]}
    - {points: [[0, 2.4], [17, 2.4], [17, 2.7], [18, 2.7], [18, 2.4], [33, 2.4], [33, 2.7], [34, 2.7], [34, 2.4], [48, 2.4], [48, 2.7], [49, 2.7], [49, 2.4], [60, 2.4], [60, 20], [59.7, 20], [59.7, 21], [60, 21], [60, 36], [59.7, 36], [59.7, 37], [60, 37], [60, 52], [59.7, 52], [59.7, 53], [60, 53], [60, 62.4]]}
    - {points: [[0, 0], [0, 2.4]]}
robot:
  speed: 1.0
  max_accel: 0.5
  max_lateral_accel: 0.6
  turn: smooth
  turn_radius: 1.0
  waypoints:
    - [1.5, 1.2]
    - [61.2, 1.2]
    - [61.2, 61.0]
# 14 people: walking both corridors back and forth (at random phases and
# offsets across the corridor) and a few wandering in corridor 1.
people:
  - {count: 6, motion: path, path: [[1.0, 1.2], [61.2, 1.2]], lateral_spread: 0.7, speed: 1.2, speed_sigma: 0.15, radius: 0.25}
  - {count: 5, motion: path, path: [[61.2, 1.0], [61.2, 61.5]], lateral_spread: 0.7, speed: 1.1, speed_sigma: 0.15, radius: 0.25}
  - {count: 3, motion: random_walk, spawn_box: [15, 0.5, 45, 1.9], speed: 0.6, speed_sigma: 0.1, radius: 0.25}
lidar:
  rate: 10
  fov: 6.283185307179586
  beams: 360
  range_min: 0.1
  range_max: 30
  range_sigma: 0.01
  dropout: 0.01
  x: 0.2
odometry:
  rate: 100
  alpha1: 0.002
  alpha2: 0.0005
  alpha3: 0.0005
  alpha4: 0.0005
imu:
  rate: 100
# RGB-D camera (Kinect / Xtion class, 640 x 480 at 30 Hz, fx = fy = 525 as the
# TUM RGB-D intrinsics) looking ahead from 1 m above the floor; the walls carry posters.
camera:
  enabled: true
  rate: 30
  width: 640
  height: 480
  fx: 525
  fy: 525
  max_depth: 10
  x: 0.1
  z: 1.0
  wall_height: 2.5
  people_range: 8
