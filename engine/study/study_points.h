#pragma once
// The points of a study (study_file.h): parameter values by the study's
// sampling method, and the runs they make (point x project x pipeline x
// seed), with the deterministic shards that `study --shard i/n` runs.

#include <string>
#include <utility>
#include <vector>

#include "engine/core/status.h"
#include "engine/study/study_file.h"

namespace locstudio {

struct StudyPoint {
  int index = 0;  // 0-based, in the order the sampling made them
  // (parameter "section.key", value as the field parses it), in the
  // study's parameter order.
  std::vector<std::pair<std::string, std::string>> values;

  // "amcl.laser_z_hit=0.7, amcl.max_particles=1000"
  std::string Label() const;
};

// Deterministic: the same study file gives the same points on every
// machine (random and lhs draw from sampling.seed). An error when a grid
// would exceed kMaxStudyPoints.
inline constexpr std::size_t kMaxStudyPoints = 1000000;
Expected<std::vector<StudyPoint>> MakeStudyPoints(const Study& study);

// A value of `p` at fraction `u` in [0, 1] of its range (log-spaced with
// p.log; rounded for an integer field), as text.
std::string RangeValue(const StudyParameter& p, double u);

struct StudyRun {
  int point = 0;
  int project = 0;       // index into Study::projects
  std::string pipeline;  // a name in Study::pipelines
  int seed = 0;
};

// Every run, ordered by project, seed, point, pipeline (a project's
// session is opened once per seed and shared by the points).
std::vector<StudyRun> StudyRuns(const Study& study, const std::vector<StudyPoint>& points);

// Shard `index` of `count` (1-based index) holds the points p with
// p % count == index - 1: every point in exactly one shard, each shard a
// spread over the whole study.
bool InShard(int point, int index, int count);
// "i/n" with 1 <= i <= n.
Expected<std::pair<int, int>> ParseShard(const std::string& text);

}  // namespace locstudio
