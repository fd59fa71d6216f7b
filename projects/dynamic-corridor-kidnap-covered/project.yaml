# dynamic-corridor-kidnap-covered: Dynamic corridor, three kidnappings, camera covered while carried
# Run it with: locstudio-batch report projects/dynamic-corridor-kidnap-covered/project.yaml --out out/dynamic-corridor-kidnap-covered --seeds 1-20
schema_version: 1
name: dynamic-corridor-kidnap-covered
input:
  simulate: scenario.yaml
  set: [camera.rate=5]   # the relocalizing pipelines query the camera at 5 Hz
map:
  file: ../dynamic-corridor/map.yaml
  keyframes: tour        # the keyframe library of a mapping tour (another seed, no kidnaps, no people)
ground_truth_points:
  every: 10
report:
  title: "Dynamic corridor, three kidnappings, camera covered while carried"
pipelines:
  - {name: mcl_reloc, pipeline: mcl_reloc, seed: 1, init: gt}
  - {name: fusion_amcl, pipeline: fusion_amcl, seed: 1, init: gt, params: {amcl: {recovery_alpha_slow: 0.001, recovery_alpha_fast: 0.1, laser_model_type: likelihood_field_prob, alpha1: 0.05, alpha2: 0.05, alpha3: 0.05, alpha4: 0.05}}}
  - {name: amcl, pipeline: amcl, seed: 1, init: gt, params: {amcl: {recovery_alpha_slow: 0.001, recovery_alpha_fast: 0.1, laser_model_type: likelihood_field_prob, alpha1: 0.05, alpha2: 0.05, alpha3: 0.05, alpha4: 0.05}}}
  - {name: emcl2, pipeline: emcl2, seed: 1, init: gt}
  - {name: mcl_reloc_global, pipeline: mcl_reloc, seed: 1, init: global}
  - {name: amcl_global, pipeline: amcl, seed: 1, init: global, params: {amcl: {recovery_alpha_slow: 0.001, recovery_alpha_fast: 0.1, laser_model_type: likelihood_field_prob, alpha1: 0.05, alpha2: 0.05, alpha3: 0.05, alpha4: 0.05}}}
