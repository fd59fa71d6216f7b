#pragma once
// The keys of a project file that Save changes, edited in the file's own
// text (engine/core/yaml_text_edit.h), so the rest of the user's file —
// comments, layout, every other key — stays byte for byte:
//   map.file, map.file_sha256, map.mask, map.mask_sha256, map.build,
//   ground_truth_points.file, ground_truth_points.file_sha256,
//   ground_truth_points.every, pipelines[i].params, pipelines[i].seed.
// A key whose new value is empty (every: 0) is removed; a parameter the new
// project does not set is removed (it runs at its default); an unchanged
// value keeps its spelling. Other differences between the file and the
// project are not Save's to write and are left as the file has them.

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/status.h"
#include "engine/project/project.h"

namespace locstudio {

// One key that differs: its path as text ("map.build",
// "pipelines[1].params.amcl.max_particles") and its values as written
// (empty = absent).
struct ProjectKeyChange {
  std::string key;
  std::string before;
  std::string after;
  std::string pipeline;  // the pipeline's name, for a parameter
};

// What would change in `text` (the project file `file`) for it to read as
// `to` in the keys above; empty when nothing does. Errors name `file`.
Expected<std::vector<ProjectKeyChange>> ProjectFileChanges(std::string_view text, const std::string& file,
                                                           const Project& to);

// `text` with those changes made in place; checked by reading it back (the
// keys then read as `to`'s). An error leaves nothing half-edited: the text
// is returned whole or not at all.
Expected<std::string> EditProjectText(std::string_view text, const std::string& file, const Project& to);

// "map.build: ground_truth -> (removed)", for a confirmation dialog.
std::string DescribeChange(const ProjectKeyChange& change);

}  // namespace locstudio
