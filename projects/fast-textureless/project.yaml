# fast-textureless: Fast motion in a textureless corridor (RGB-TOF paper's failure cases)
# Run it with: locstudio-batch report projects/fast-textureless/project.yaml --out out/fast-textureless
schema_version: 1
name: fast-textureless
input:
  simulate: scenario.yaml   # camera on: the visual pipelines below use its frames
map:
  file: map.yaml
ground_truth_points:
  every: 10
report:
  title: "Fast motion in a textureless corridor (RGB-TOF paper's failure cases)"
pipelines:
  - {name: mcl, pipeline: mcl, seed: 1, init: gt}
  - {name: amcl, pipeline: amcl, seed: 1, init: gt}
  - {name: emcl2, pipeline: emcl2, seed: 1, init: gt}
  - {name: lidar_odom, pipeline: lidar_odom, seed: 1, init: gt}
  - {name: vo, pipeline: vo, seed: 1, init: gt}
  - {name: vo_opencv_rgbd, pipeline: vo_opencv_rgbd, seed: 1, init: gt}
  - {name: vio_ekf, pipeline: vio_ekf, seed: 1, init: gt}
