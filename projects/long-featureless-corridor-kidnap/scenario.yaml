# long-featureless-corridor-kidnap: Long featureless corridor, two kidnappings
# The kidnap variant of projects/long-featureless-corridor (Chen et al., Sec. 7.3): its scenario with the robot
# carried elsewhere mid-run.
base: ../long-featureless-corridor/scenario.yaml
kidnaps:
  - {t: 25, pose: [50, 1.1, 0], resume: 1}
  - {t: 55, pose: [25, 1.1, 0], resume: 1}
