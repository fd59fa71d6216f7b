# long-featureless-corridor-kidnap-covered: Long featureless corridor, two kidnappings, camera covered while carried
# The kidnap variant of projects/long-featureless-corridor (Chen et al., Sec. 7.3): its scenario with the robot
# carried elsewhere mid-run, the camera covered while it is carried.
base: ../long-featureless-corridor/scenario.yaml
kidnaps:
  - {t: 25, pose: [50, 1.1, 0], resume: 1}
  - {t: 55, pose: [25, 1.1, 0], resume: 1}
camera_covers:
  - {t: 24, duration: 2}
  - {t: 54, duration: 2}
