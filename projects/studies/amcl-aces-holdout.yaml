# Does the best set of amcl-intel-corridor.yaml carry over to a log it never
# saw? Two points on the ACES building (projects/carmen/aces): point 0 is
# AMCL's defaults, point 1 the study's best ATE (point 86 of its report,
# param_sets.yaml "amcl-intel-corridor best ate (point 86)"), each over 10
# seeds of the filter.
#   locstudio-batch study projects/studies/amcl-aces-holdout.yaml --out out/aces-holdout --jobs 2
#   locstudio-batch study report out/aces-holdout --out out/aces-holdout-report
schema_version: 1
name: amcl-aces-holdout
project: ../carmen/aces/project.yaml
pipelines: [amcl]
sampling: {method: list}
parameters:
  amcl.laser_z_hit: {values: [0.5, 0.46026]}
  amcl.laser_sigma_hit: {values: [0.2, 0.205663]}
  amcl.alpha1: {values: [0.05, 0.0436868]}
  amcl.alpha2: {values: [0.05, 0.00727036]}
  amcl.alpha3: {values: [0.05, 0.00785521]}
  amcl.alpha4: {values: [0.05, 0.0138845]}
  amcl.max_particles: {values: [2000, 1993]}
seeds: 1-10
metrics: [ate, rmse_xy, cpu_per_update, lost_s]
objectives: [{metric: ate, goal: min}, {metric: cpu_per_update, goal: min}]
