# office-kidnap: the kidnap benchmark of Chen et al., Sec. 7.3 (Fig. 16) on a simulated office
# Run it with: locstudio-batch report projects/office-kidnap/project.yaml --out out/office-kidnap
# The benchmark over seeds:  ... --seeds 1-20 (kidnaps.md, kidnaps.csv, plots/kidnaps.png)
schema_version: 1
name: office-kidnap
input:
  simulate: scenario.yaml
  set: [camera.rate=5]   # the relocalizing pipelines query the camera at 5 Hz
map:
  file: map.yaml
  keyframes: tour        # the keyframe library of a mapping tour of the same office (another seed, no kidnaps)
ground_truth_points:
  every: 10
report:
  title: "Office with three kidnappings (Chen et al., Secs. 4 and 7.3)"
# "original AMCL": nav2's AMCL with random-particle injection; "fusion AMCL":
# its weights multiplied by a GIST likelihood; ours: MCL relocalized from the keyframes.
pipelines:
  - {name: mcl_reloc, pipeline: mcl_reloc, seed: 1, init: gt}
  - name: fusion_amcl
    pipeline: fusion_amcl
    seed: 1
    init: gt
    params: {amcl: {recovery_alpha_slow: 0.001, recovery_alpha_fast: 0.1, laser_model_type: likelihood_field_prob, alpha1: 0.05, alpha2: 0.05, alpha3: 0.05, alpha4: 0.05}}
  - name: amcl
    pipeline: amcl
    seed: 1
    init: gt
    params: {amcl: {recovery_alpha_slow: 0.001, recovery_alpha_fast: 0.1, laser_model_type: likelihood_field_prob, alpha1: 0.05, alpha2: 0.05, alpha3: 0.05, alpha4: 0.05}}
  - {name: emcl2, pipeline: emcl2, seed: 1, init: gt, params: {emcl2: {scan_increment: 12}}}
  # Global localization from an unknown start: ours against AMCL's uniform cloud.
  - {name: mcl_reloc_global, pipeline: mcl_reloc, seed: 1, init: global}
  - name: amcl_global
    pipeline: amcl
    seed: 1
    init: global
    params: {amcl: {recovery_alpha_slow: 0.001, recovery_alpha_fast: 0.1, laser_model_type: likelihood_field_prob, alpha1: 0.05, alpha2: 0.05, alpha3: 0.05, alpha4: 0.05}}
