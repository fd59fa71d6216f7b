# dynamic-corridor study: AMCL's laser model and particle budget over the
# dynamic corridor (people walking, doors and carts changed since the map).
# Run it with:
#   locstudio-batch study projects/dynamic-corridor/study.yaml --out out/dc-study --jobs 2
#   locstudio-batch study report out/dc-study --out out/dc-study-report
# or sharded: scripts/study-parallel.sh projects/dynamic-corridor/study.yaml out/dc-study 4
schema_version: 1
name: dynamic-corridor-amcl
project: project.yaml
pipelines: [amcl]
set: [camera.enabled=false]   # AMCL needs no camera: the simulation skips rendering it
sampling: {method: lhs, points: 24, seed: 1}
parameters:
  amcl.laser_z_hit: {range: [0.5, 0.99]}
  amcl.laser_sigma_hit: {range: [0.05, 0.5], log: true}
  amcl.max_particles: {range: [500, 4000]}   # min_particles stays at its 500
seeds: [1]
metrics: [ate, rmse_xy, cpu_per_update, lost_s]
objectives: [{metric: rmse_xy, goal: min}, {metric: cpu_per_update, goal: min}]
