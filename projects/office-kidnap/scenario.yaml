# office-kidnap: a 24 x 16 m office, a hallway with three rooms on each side
# (a table in each), toured room by room. Three times the robot is lifted
# and put down elsewhere without odometry knowing (the kidnapped-robot tests
# of Chen et al., Sec. 4, Fig. 12: "three kidnappings"); it then drives on
# from the waypoint given by `resume`.
scenario:
  name: office-kidnap
  seed: 3
  duration: 160
world:
  resolution: 0.05
  margin: 1.0
  appearance: textured
  walls:
    - {box: [0, 0, 24, 16]}
    - [0, 7, 3.4, 7]
    - [4.6, 7, 11.4, 7]
    - [12.6, 7, 19.4, 7]
    - [20.6, 7, 24, 7]
    - [0, 9, 3.4, 9]
    - [4.6, 9, 11.4, 9]
    - [12.6, 9, 19.4, 9]
    - [20.6, 9, 24, 9]
    - [8, 0, 8, 7]
    - [16, 0, 16, 7]
    - [8, 9, 8, 16]
    - [16, 9, 16, 16]
    - {box: [5.5, 4.5, 7.2, 6.2]}
    - {box: [5.5, 9.8, 7.2, 11.3]}
    - {box: [13.5, 4.5, 15.2, 6.2]}
    - {box: [13.5, 9.8, 15.2, 11.3]}
    - {box: [21.5, 4.5, 23.2, 6.2]}
    - {box: [21.5, 9.8, 23.2, 11.3]}
  # The tables are plain to the camera; the room walls carry posters.
  regions:
    - {box: [5.4, 4.4, 7.3, 6.3], appearance: plain}
    - {box: [5.4, 9.7, 7.3, 11.4], appearance: plain}
    - {box: [13.4, 4.4, 15.3, 6.3], appearance: plain}
    - {box: [13.4, 9.7, 15.3, 11.4], appearance: plain}
    - {box: [21.4, 4.4, 23.3, 6.3], appearance: plain}
    - {box: [21.4, 9.7, 23.3, 11.4], appearance: plain}
robot:
  speed: 0.7
  max_accel: 0.4
  turn: in_place
  turn_rate: 1.0
  turn_accel: 2.0
  waypoints:
    - [2, 8]
    - [4, 8]
    - [4, 4]
    - [6, 2]
    - [2, 2]
    - [4, 4]
    - [4, 8]
    - [12, 8]
    - [12, 12]
    - [14, 14]
    - [10, 14]
    - [12, 12]
    - [12, 8]
    - [20, 8]
    - [20, 4]
    - [22, 2]
    - [18, 2]
    - [20, 4]
    - [20, 8]
    - [20, 12]
    - [22, 14]
    - [18, 14]
    - [20, 12]
    - [20, 8]
    - [4, 8]
    - [4, 12]
    - [6, 14]
    - [2, 14]
    - [4, 12]
    - [4, 8]
    - [12, 8]
kidnaps:
  - {t: 30, pose: [12, 12, 1.5708], resume: 9}    # from room S1 into room N2
  - {t: 60, pose: [20, 4, -1.5708], resume: 15}   # from room N2 into room S3
  - {t: 100, pose: [4, 12, 0.0], resume: 26}      # from the door of room S3 into room N1
# A Hokuyo UST-10LX as on the paper's robot: 270 degrees, 0.25 degree steps, 10 m.
lidar:
  rate: 10
  fov: 4.71238898038469
  beams: 1081
  range_min: 0.06
  range_max: 10
  range_sigma: 0.01
  x: 0.2
odometry:
  rate: 50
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
