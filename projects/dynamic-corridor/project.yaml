# dynamic-corridor: Dynamic corridor (VACF Sec. 4.1): two 60 m corridors, 20 people walking, doors and carts changed since the map
# Run it with: locstudio-batch report projects/dynamic-corridor/project.yaml --out out/dynamic-corridor
schema_version: 1
name: dynamic-corridor
input:
  simulate: scenario.yaml
  set: [scenario.duration=125]   # both corridors, camera on (the visual pipelines use its frames)
map:
  file: map.yaml          # the building as it was mapped: before the doors and carts changed
ground_truth_points:
  every: 10
report:
  title: "Dynamic corridor (VACF Sec. 4.1): people walking, doors and carts changed since the map"
  error_map.runs: all   # a heat map per method, to compare where each erred
pipelines:
  - {name: mcl, pipeline: mcl, seed: 1, init: gt}
  - {name: amcl, pipeline: amcl, seed: 1, init: gt}
  - {name: emcl2, pipeline: emcl2, seed: 1, init: gt, params: {emcl2: {num_particles: 500}}}
  - {name: lidar_odom, pipeline: lidar_odom, seed: 1, init: gt}
  - {name: vo, pipeline: vo, seed: 1, init: gt}
  - {name: vacf, pipeline: vacf, seed: 1, init: gt, params: {vacf: {pl: mcl}}}
