# static-corridor: Static corridor: the two 60 m corridors without people
# Run it with: locstudio-batch report projects/static-corridor/project.yaml --out out/static-corridor
schema_version: 1
name: static-corridor
input:
  simulate: scenario.yaml   # camera on: the visual pipelines below use its frames
map:
  file: map.yaml
ground_truth_points:
  every: 10
report:
  title: "Static corridor: the two 60 m corridors without people"
  error_map.runs: all   # a heat map per method, to compare where each erred
pipelines:
  - {name: mcl, pipeline: mcl, seed: 1, init: gt}
  - {name: amcl, pipeline: amcl, seed: 1, init: gt}
  - {name: emcl2, pipeline: emcl2, seed: 1, init: gt}
  - {name: lidar_odom, pipeline: lidar_odom, seed: 1, init: gt}
  - {name: vo, pipeline: vo, seed: 1, init: gt}
  - {name: vo_opencv_rgbd, pipeline: vo_opencv_rgbd, seed: 1, init: gt}
  - {name: vio_ekf, pipeline: vio_ekf, seed: 1, init: gt}
  - {name: vacf, pipeline: vacf, seed: 1, init: gt, params: {vacf: {pl: mcl}}}
