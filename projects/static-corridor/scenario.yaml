# static-corridor: two 60 m corridors joined at a corner, as in the VACF paper
# (Kang & Lee, Sec. 4.1: "two long corridor segments with few features",
# "long corridor sections of about 60 m"). Corridor 1 runs along +x, corridor
# 2 along +y; the walls have a few door recesses, five doorways into rooms
# (two of them shut), and nothing else.
# map.yaml/map.pgm beside this file are rasterized from these walls by
# tests/sim/presets_test.cpp (RegenerateBundledMaps).
scenario:
  name: static-corridor
  seed: 11
  duration: 125
  ground_truth_rate: 100
world:
  resolution: 0.05
  margin: 1.0
  appearance: textured
  walls:
    - {points: [[0, 0], [10, 0], [10, -0.12], [11, -0.12], [11, 0], [25, 0]]}
    - {points: [[26, 0], [40, 0]]}
    - {points: [[41, 0], [62.4, 0], [62.4, 12], [62.52, 12], [62.52, 13], [62.4, 13], [62.4, 28]]}
    - {points: [[62.4, 29], [62.4, 44], [62.52, 44], [62.52, 45], [62.4, 45], [62.4, 62.4], [60, 62.4]]}
    - {points: [[0, 2.4], [17, 2.4], [17, 2.52], [18, 2.52], [18, 2.4], [33, 2.4]]}
    - {points: [[34, 2.4], [48, 2.4], [48, 2.52], [49, 2.52], [49, 2.4], [60, 2.4], [60, 20], [59.88, 20], [59.88, 21], [60, 21], [60, 36], [59.88, 36], [59.88, 37], [60, 37], [60, 52]]}
    - {points: [[60, 53], [60, 62.4]]}
    - {points: [[0, 0], [0, 2.4]]}
    # Five rooms, 3 m wide and 2.5 m deep, behind 1 m doorways.
    - {points: [[24, 0], [24, -2.5], [27, -2.5], [27, 0]]}
    - {points: [[39, 0], [39, -2.5], [42, -2.5], [42, 0]]}
    - {points: [[32, 2.4], [32, 4.9], [35, 4.9], [35, 2.4]]}
    - {points: [[62.4, 27], [64.9, 27], [64.9, 30], [62.4, 30]]}
    - {points: [[60, 51], [57.5, 51], [57.5, 54], [60, 54]]}
    # The dynamic corridor's doors shut and carts where its map has them
    # (projects/dynamic-corridor/scenario.yaml, the walls marked `removed`).
    - {points: [[40, 0], [41, 0]]}
    - {points: [[60, 52], [60, 53]]}
    - {box: [20, 1.95, 20.8, 2.35]}
    - {box: [60.05, 30, 60.45, 30.8]}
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
lidar:
  rate: 10
  fov: 6.283185307179586
  beams: 360
  range_min: 0.1
  range_max: 20
  range_sigma: 0.01
  dropout: 0.03
  x: 0.2
odometry:
  rate: 100
  alpha1: 0.02
  alpha2: 0.005
  alpha3: 0.02
  alpha4: 0.005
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
