# aces: the ACES building (Austin) CARMEN log, 440 scans of long corridors
# around a square courtyard, loops closed by its "-corrected" poses (the
# ground truth; the map is built from them). Outside every bundled study.
# The log is read from the data folder, $LOCSTUDIO_DATA_DIR (default: the
# shared/data folder beside the repository):
#   LOCSTUDIO_DATA_DIR=/path/to/data locstudio-batch report projects/carmen/aces/project.yaml --out out/aces
schema_version: 1
name: aces
input:
  log: ${LOCSTUDIO_DATA_DIR:-../../../../shared/data}/carmen/aces-corrected.log.gz
map:
  build: ground_truth
ground_truth_points:
  every: 60
report:
  title: "ACES building, Austin (CARMEN, corrected poses)"
pipelines:   # mcl and amcl: the defaults suit the CARMEN logs; emcl2: projects/carmen/params.yaml
  - {name: amcl, pipeline: amcl, seed: 1, init: gt}
  - {name: mcl, pipeline: mcl, seed: 1, init: gt}
  - {name: emcl2, pipeline: emcl2, seed: 1, init: gt,
     params: {emcl2: {odom_fw_dev_per_fw: 0.05, odom_fw_dev_per_rot: 0.02, odom_rot_dev_per_fw: 0.02, odom_rot_dev_per_rot: 0.05}}}
