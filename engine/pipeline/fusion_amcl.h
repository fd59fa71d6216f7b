#pragma once
// "fusion AMCL", the comparator of Chen et al., "A Study of Sensor-Fusion
// Mechanism for Mobile Robot Global Localization", Sec. 7.3 (their refs.
// 32-33): AMCL whose particle weights are multiplied by a visual
// likelihood from GIST retrieval, instead of relocalizing from the camera.
// Its recovery from a kidnap is AMCL's own random-particle injection; the
// camera only reweighs the particles (the averages w_slow / w_fast that
// drive the injection stay the laser's: with them reweighed too, every
// wrong retrieval scattered a filter that tracked, measured on the office).
//
// The camera also proposes where AMCL's random particles go (the
// sensor-resetting idea of refs. 32-33: vision says where the robot may be,
// the laser judges): of the particles AMCL injects (Table 8.3, lines
// 13-14), a share inject_share is drawn around the retrieved keyframes
// (a keyframe by its weight below, then N(p_k, inject_sigma^2) and
// N(yaw_k, inject_sigma_yaw^2), kept only on a free cell), the rest
// uniformly. Without it the camera can only reweigh particles that are
// already near the place, which after a kidnap across the map almost none
// are. Measured on office-kidnap (seeds 1-5, before this proposal): fusion
// AMCL recovered 3 of 15 kidnaps, AMCL alone 5, none within 2 s.
//
// The paper gives no formula; ours, per query frame (at most every
// query_interval_s), from its top_n keyframes (Eq. 1) with normalized
// similarities d_nrs (pose_judgement.h):
//   v(x) = floor + (1 - floor) * max_k (d_nrs_k / d_nrs_best)^exponent
//              * exp(-|x - p_k|^2 / (2 sigma^2)) * exp(-dyaw_k^2 / (2 sigma_yaw^2)),
// p_k the keyframe's planar pose; applied at the next filter update. The
// floor keeps a particle far from every retrieved keyframe alive (a wrong
// retrieval must not empty the right place): on office-kidnap (seed 1) a
// floor of 0.1 recovered one kidnap of three, 0.3 two, AMCL alone two but
// later (23 and 49 s against 18 and 9 s).

#include "engine/core/config.h"
#include "engine/pipeline/registry.h"

namespace locstudio {

struct FusionAmclConfig {
  int top_n = 10;                     // keyframes retrieved per query frame
  double sigma_m = 1.0;               // position spread of a keyframe's likelihood
  double sigma_yaw_rad = 0.5;         // heading spread
  double exponent = 10.0;             // sharpness of the similarity weighting
  double floor = 0.3;                 // likelihood far from every retrieved keyframe
  double query_interval_s = 0.2;      // camera frames queried at most this often
  double inject_share = 0.5;          // of AMCL's injected particles, drawn around the retrieved keyframes
  double inject_sigma_m = 0.3;        // their position spread
  double inject_sigma_yaw_rad = 0.2;  // their heading spread

  static const FieldTable<FusionAmclConfig>& Fields();
  Status Validate() const;
};

// "fusion_amcl": `amcl` makes the AMCL factory (section "amcl").
LocalizerEntry FusionAmclEntry(std::function<std::unique_ptr<LocalizerFactory>()> amcl);

}  // namespace locstudio
