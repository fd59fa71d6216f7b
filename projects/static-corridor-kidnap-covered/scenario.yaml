# static-corridor-kidnap-covered: Static corridor, three kidnappings, camera covered while carried
# The kidnap variant of projects/static-corridor (Chen et al., Sec. 7.3): its scenario with the robot
# carried elsewhere mid-run, the camera covered while it is carried.
base: ../static-corridor/scenario.yaml
kidnaps:
  - {t: 20, pose: [45, 1.2, 0], resume: 1}       # 25 m on along the first corridor
  - {t: 50, pose: [61.2, 40, 1.5708], resume: 2}  # up the second corridor
  - {t: 70, pose: [20, 1.2, 0], resume: 1}        # back into the first corridor
camera_covers:
  - {t: 19, duration: 2}
  - {t: 49, duration: 2}
  - {t: 69, duration: 2}
