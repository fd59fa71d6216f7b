# fast-textureless: two laps of a 30 x 16 m loop corridor (2.5 m wide) at
# 1-1.5 m/s with smooth turns, past white walls with textured stretches: the fast-motion /
# low-texture failure case of RGB-D odometry in "Accurate 3D Localization
# Using RGB-TOF Camera and IMU for Industrial Mobile Robots", Sec. 5 (fast
# motion at 1 m/s and more, white walls with few features, matches lost
# during rotation along curves). Odometry and IMU at 100 Hz for VO+IMU fusion.
scenario:
  name: fast-textureless
  seed: 9
  duration: 125
world:
  resolution: 0.05
  margin: 1.0
  appearance: plain
  # White walls (appearance: plain) with textured stretches (posters,
  # doors) of 2.5-6 m, staggered on the two sides of each straight, and on
  # each straight a white-wall stretch of 4-9 m where both sides are plain
  # (bottom x 12-20, right y 7-11, top x 10-19, left y 5-9): 72 of the 164 m
  # of wall carry texture. So a camera sees features along most of a
  # straight, then none for 3-6 s at 1.5 m/s, and the walls it faces when it
  # approaches a corner are plain (the paper's white walls and curves, Sec.
  # 5). The walls are split where a stretch begins and ends (the same lines
  # as two boxes: the bundled map is unchanged).
  walls:
    - {points: [[0, 0], [3, 0], [9, 0], [20, 0], [26, 0], [30, 0], [30, 3], [30, 7], [30, 11], [30, 14], [30, 16],
                [26, 16], [20, 16], [10, 16], [4, 16], [0, 16], [0, 13], [0, 9], [0, 5], [0, 2]], closed: true}
    - {points: [[2.5, 2.5], [6, 2.5], [12, 2.5], [22, 2.5], [27.5, 2.5], [27.5, 4], [27.5, 7], [27.5, 11],
                [27.5, 13.5], [25, 13.5], [19, 13.5], [8, 13.5], [2.5, 13.5], [2.5, 10], [2.5, 5]], closed: true}
  regions:
    - {box: [2.9, -0.1, 9.1, 0.1], appearance: textured}      # outer wall, bottom straight
    - {box: [19.9, -0.1, 26.1, 0.1], appearance: textured}
    - {box: [5.9, 2.4, 12.1, 2.6], appearance: textured}      # inner wall, bottom straight
    - {box: [21.9, 2.4, 27.6, 2.6], appearance: textured}
    - {box: [29.9, 2.9, 30.1, 7.1], appearance: textured}     # outer wall, right straight
    - {box: [29.9, 10.9, 30.1, 14.1], appearance: textured}
    - {box: [27.4, 3.9, 27.6, 7.1], appearance: textured}     # inner wall, right straight
    - {box: [27.4, 10.9, 27.6, 13.6], appearance: textured}
    - {box: [19.9, 15.9, 26.1, 16.1], appearance: textured}   # outer wall, top straight
    - {box: [3.9, 15.9, 10.1, 16.1], appearance: textured}
    - {box: [18.9, 13.4, 25.1, 13.6], appearance: textured}   # inner wall, top straight
    - {box: [2.4, 13.4, 8.1, 13.6], appearance: textured}
    - {box: [-0.1, 8.9, 0.1, 13.1], appearance: textured}     # outer wall, left straight
    - {box: [-0.1, 1.9, 0.1, 5.1], appearance: textured}
    - {box: [2.4, 9.9, 2.6, 13.6], appearance: textured}      # inner wall, left straight
    - {box: [2.4, 2.4, 2.6, 5.1], appearance: textured}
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
# RGB-D camera (640 x 480 at 30 Hz, fx = fy = 525) at 1 m. The paper
# (Sec. 5) names blur during fast motion, too few features on white walls
# and lost matches in turns, but gives no exposure or depth-return figures;
# ours: a 15 ms exposure (indoor auto-exposure under artificial light is
# 10-33 ms), so a smooth turn at ~1.2 rad/s smears the image over ~10 px
# (omega fx exposure) and the near walls blur at 1.5 m/s; no depth beyond
# 75 degrees of incidence (the side walls farther than ~4.7 m ahead and the
# floor beyond ~3.7 m) or below intensity 20 of 255 (dark poster parts); a
# lens blur of 1 px (sigma, a soft RGB camera), so that fewer of the
# renderer's staircase edges along the wall / floor / ceiling lines pass for
# corners. Nothing here is tuned to a method: bench_camera_effects measures
# the GFTT corners this gives along the run.
camera:
  enabled: true
  rate: 30
  width: 640
  height: 480
  fx: 525
  fy: 525
  max_depth: 10
  psf_sigma: 1.0
  exposure: 0.015
  max_incidence_deg: 75
  dark_level: 20
  x: 0.1
  z: 1.0
  wall_height: 2.5
  people_range: 8
