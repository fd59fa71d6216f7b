# dynamic-corridor: Dynamic corridor (VACF Sec. 4.1): two 60 m corridors with 14 people walking
# Run it with: locstudio-batch report projects/dynamic-corridor/project.yaml --out out/dynamic-corridor
schema_version: 1
name: dynamic-corridor
input:
  simulate: scenario.yaml
  set: [scenario.duration=60, camera.enabled=false]   # the first corridor, LiDAR only: a report in seconds
map:
  build: ground_truth     # mapped from the simulated scans at the true poses
ground_truth_points:
  every: 10
report:
  title: "Dynamic corridor (VACF Sec. 4.1): the first 60 s, people walking the corridor"
  map_height: 340
pipelines:
  - {name: mcl, pipeline: mcl, seed: 1, init: gt}
  - {name: amcl, pipeline: amcl, seed: 1, init: gt}
  - {name: emcl2, pipeline: emcl2, seed: 1, init: gt, params: {emcl2: {num_particles: 500}}}
  - {name: lidar_odom, pipeline: lidar_odom, seed: 1, init: gt}
