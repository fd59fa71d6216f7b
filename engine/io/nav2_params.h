#pragma once
// Loading a real nav2 params file (nav2_bringup's nav2_params.yaml layout):
//
//   amcl:
//     ros__parameters:
//       alpha1: 0.2
//       ...
//   bt_navigator:
//     ros__parameters: ...
//
// Only the `amcl` node is read; other nodes are ignored. Inside it:
//  * keys with a meaning here are applied: the AMCL field names, the
//    nav2 spellings of the laser mixture (z_hit, z_short, z_max, z_rand,
//    sigma_hit, lambda_short -> laser_*), robot_model_type values
//    "nav2_amcl::DifferentialMotionModel" / "nav2_amcl::OmniMotionModel",
//    and the ROS 1 amcl names (laser_max_beams, kld_err, kld_z,
//    odom_alpha1..5, odom_model_type diff|omni[-corrected]);
//  * keys that mean nothing offline (frame ids, topics, TF, initial pose,
//    beam skipping, use_sim_time, ...) are accepted and reported as ignored;
//  * any other key is an error naming the key, the file and the line.
//
// Writing (a parameter set of the amcl pipeline exported for nav2): every
// field of the AMCL section under amcl: ros__parameters:, in nav2's
// spellings where nav2 has its own (z_hit, sigma_hit, lambda_short, ...,
// robot_model_type nav2_amcl::DifferentialMotionModel), the others under
// our names, which LoadNav2AmclParams reads too: what is written reads
// back to the same values.

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/status.h"

namespace locstudio {

// Whether `path` is laid out as a nav2 params file (a top-level node with
// a `ros__parameters` mapping), not as our sections; false when it cannot
// be read or parsed (the loader then says why).
bool IsNav2ParamsFile(const std::string& path);

// Applies the file's amcl parameters to `amcl`, the AMCL section's view
// (e.g. Bind("amcl", amcl_config)), through its field table; fields the
// file does not set keep their values, and on an error none changes. The
// keys accepted but not applied go to *ignored, in file order.
Status LoadNav2AmclParams(const std::string& path, ConfigView& amcl, std::vector<std::string>* ignored = nullptr);
// Same for text; `source` names the file in messages.
Status LoadNav2AmclParamsText(std::string_view text, const std::string& source, ConfigView& amcl,
                              std::vector<std::string>* ignored = nullptr);

// The AMCL section's values as a nav2 params file (see above); `comment`
// lines (without '#') head the file.
std::string Nav2AmclParamsText(const ConfigView& amcl, const std::vector<std::string>& comment = {});
// Writes that text to `path` atomically.
Status WriteNav2AmclParams(const std::string& path, const ConfigView& amcl,
                           const std::vector<std::string>& comment = {});

}  // namespace locstudio
