# long-featureless-corridor: one straight 80 m x 2.2 m corridor with plain
# walls and nothing on them. Away from its ends (out of LiDAR range) every
# scan is two parallel lines: the rank-deficient case of the VACF paper
# (Kang & Lee, Sec. 2.1, Fig. 1b): nothing constrains the position along the
# corridor, and the plain walls give the camera nothing either.
scenario:
  name: long-featureless-corridor
  seed: 5
  duration: 110
world:
  resolution: 0.05
  margin: 1.0
  appearance: plain
  walls:
    - {box: [0, 0, 80, 2.2]}
robot:
  speed: 0.8
  max_accel: 0.4
  turn: smooth
  waypoints:
    - [2, 1.1]
    - [78, 1.1]
lidar:
  rate: 10
  fov: 4.71238898038469
  beams: 541
  range_min: 0.1
  range_max: 20
  range_sigma: 0.01
  x: 0.2
odometry:
  rate: 100
imu:
  rate: 100
# RGB-D camera (640 x 480 at 30 Hz, fx = fy = 525) at 1 m: the plain walls
# give it almost no features (the low-texture case).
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
