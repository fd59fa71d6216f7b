# fast-textureless: two laps of a 30 x 16 m loop corridor at 1-1.5 m/s with
# smooth turns, past plain walls: the fast-motion / low-texture failure case
# of RGB-D odometry ("Accurate 3D Localization Using RGB-TOF Camera and IMU",
# Sec. V). Odometry and IMU at 100 Hz for VO+IMU fusion.
scenario:
  name: fast-textureless
  seed: 9
  duration: 125
world:
  resolution: 0.05
  margin: 1.0
  appearance: plain
  walls:
    - {box: [0, 0, 30, 16]}
    - {box: [2.5, 2.5, 27.5, 13.5]}
robot:
  speed: 1.2
  max_accel: 1.0
  max_lateral_accel: 1.5
  turn: smooth
  turn_radius: 1.0
  waypoints:
    - [1.25, 1.25]
    - {x: 28.75, y: 1.25, speed: 1.5}
    - {x: 28.75, y: 14.75, speed: 1.2}
    - {x: 1.25, y: 14.75, speed: 1.5}
    - {x: 1.25, y: 1.25, speed: 1.2}
    - {x: 28.75, y: 1.25, speed: 1.5}
    - {x: 28.75, y: 14.75, speed: 1.2}
    - {x: 1.25, y: 14.75, speed: 1.5}
    - {x: 1.25, y: 3.0, speed: 1.0}
lidar:
  rate: 10
  fov: 6.283185307179586
  beams: 360
  range_min: 0.1
  range_max: 30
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
