# office-kidnap-covered: projects/office-kidnap with the camera covered while
# the robot is carried (from 1 s before each kidnap to 1 s after it): the
# relocalization must wait for the lens and must not trust the black frames.
base: ../office-kidnap/scenario.yaml
camera_covers:
  - {t: 29, duration: 2}
  - {t: 59, duration: 2}
  - {t: 99, duration: 2}
