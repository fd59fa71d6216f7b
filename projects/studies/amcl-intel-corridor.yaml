# AMCL's laser and motion models and its particle budget, tuned over a real
# log and a simulated world at once: the Intel Research Lab (CARMEN, 910
# scans; needs $LOCSTUDIO_DATA_DIR, see projects/carmen/intel/project.yaml)
# and the dynamic corridor (VACF Sec. 4.1: people walking, doors and carts
# changed since the map). 200 Latin-hypercube points x 2 projects x 3 seeds
# = 1200 runs, about 6 minutes with --jobs 2 on a 2-core machine.
#   locstudio-batch study projects/studies/amcl-intel-corridor.yaml --out out/amcl-study --jobs 2
#   locstudio-batch study report out/amcl-study --out out/amcl-study-report
# or in four shards (GNU parallel), merged:
#   scripts/study-parallel.sh projects/studies/amcl-intel-corridor.yaml out/amcl-study-4 4
# The report's param_sets.yaml holds the best sets; the ACES log
# (projects/carmen/aces), outside the study, checks that they carry over.
schema_version: 1
name: amcl-intel-corridor
projects: [../carmen/intel/project.yaml, ../dynamic-corridor/project.yaml]
pipelines: [amcl]
set: [camera.enabled=false]   # AMCL needs no camera: the corridor's simulation skips rendering it
sampling: {method: lhs, points: 200, seed: 17}
parameters:
  amcl.laser_z_hit: {range: [0.2, 0.99]}
  amcl.laser_sigma_hit: {range: [0.03, 0.5], log: true}
  amcl.alpha1: {range: [0.005, 0.5], log: true}
  amcl.alpha2: {range: [0.005, 0.5], log: true}
  amcl.alpha3: {range: [0.005, 0.5], log: true}
  amcl.alpha4: {range: [0.005, 0.5], log: true}
  amcl.max_particles: {range: [500, 5000]}   # min_particles stays at its 500
seeds: 1-3
metrics: [ate, rmse_xy, cpu_per_update, lost_s]
objectives: [{metric: ate, goal: min}, {metric: cpu_per_update, goal: min}]
