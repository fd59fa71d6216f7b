# static-corridor-kidnap: Static corridor, three kidnappings
# The kidnap variant of projects/static-corridor (Chen et al., Sec. 7.3): its scenario with the robot
# carried elsewhere mid-run.
base: ../static-corridor/scenario.yaml
kidnaps:
  - {t: 20, pose: [45, 1.2, 0], resume: 1}       # 25 m on along the first corridor
  - {t: 50, pose: [61.2, 40, 1.5708], resume: 2}  # up the second corridor
  - {t: 70, pose: [20, 1.2, 0], resume: 1}        # back into the first corridor
