# long-featureless-corridor: Long featureless corridor: rank-deficient scans along the corridor axis
# Run it with: locstudio-batch report projects/long-featureless-corridor/project.yaml --out out/long-featureless-corridor
schema_version: 1
name: long-featureless-corridor
input:
  simulate: scenario.yaml
  set: [camera.enabled=false]   # the report needs no camera frames
map:
  file: map.yaml
ground_truth_points:
  every: 10
report:
  title: "Long featureless corridor: rank-deficient scans along the corridor axis"
pipelines:
  - {name: mcl, pipeline: mcl, seed: 1, init: gt}
  - {name: amcl, pipeline: amcl, seed: 1, init: gt}
  - {name: emcl2, pipeline: emcl2, seed: 1, init: gt}
  - {name: lidar_odom, pipeline: lidar_odom, seed: 1, init: gt}
