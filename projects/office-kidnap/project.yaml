# office-kidnap: Office with three kidnappings (Chen et al., Sec. 4)
# Run it with: locstudio-batch report projects/office-kidnap/project.yaml --out out/office-kidnap
schema_version: 1
name: office-kidnap
input:
  simulate: scenario.yaml
  set: [camera.enabled=false]   # the report needs no camera frames
map:
  file: map.yaml
ground_truth_points:
  every: 10
report:
  title: "Office with three kidnappings (Chen et al., Sec. 4)"
pipelines:
  - {name: mcl, pipeline: mcl, seed: 1, init: gt}
  - {name: amcl, pipeline: amcl, seed: 1, init: gt}
  - {name: emcl2, pipeline: emcl2, seed: 1, init: gt}
  - {name: lidar_odom, pipeline: lidar_odom, seed: 1, init: gt}
