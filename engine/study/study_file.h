#pragma once
// study.yaml: a parameter study over projects, seeds and thresholds, read as
// strictly as project.yaml (unknown keys, bad values and parameters the
// pipelines do not have are errors naming file:line).
//
//   schema_version: 1
//   name: amcl-laser
//   projects: [project.yaml, ../carmen/project.yaml]  # or  project: project.yaml
//   pipelines: [amcl]          # names of pipelines in every project
//   set: [camera.enabled=false]  # scenario overrides for simulated projects (after input.set)
//   sampling: {method: lhs, points: 200, seed: 7}      # grid | list | random | lhs
//   parameters:
//     amcl.laser_z_hit: {range: [0.5, 0.99]}
//     amcl.laser_sigma_hit: {range: [0.05, 0.4], log: true}
//     amcl.max_particles: {values: [500, 1000, 2000]}
//   seeds: 1-3                 # or [1, 2, 3]
//   metrics: [ate, rmse_xy, cpu_per_update]
//   objectives: [{metric: ate, goal: min}, {metric: cpu_per_update, goal: min}]
//
// Sampling (engine/study/study_points.h makes the points):
//  * grid: the Cartesian product of every parameter's values; a range is
//    `steps` values from its low to its high end (evenly, or evenly in the
//    logarithm with log: true);
//  * list: point i takes the i-th value of every parameter (all lists of one
//    length);
//  * random: `points` draws, each parameter uniform over its range (or over
//    its values);
//  * lhs: `points` draws of a Latin hypercube: each parameter's range cut
//    into `points` strata, each stratum used once, in an order of its own.
// A parameter without range or values spans its field's own range (the
// field table's min and max) when that is finite; an integer field's value
// is rounded. `sampling.seed` fixes the random and lhs draws.
//
// A run is one point on one project with one pipeline and one seed. On a
// simulated project the seed is the simulation's (as `report --seeds`): the
// input is simulated with it and each pipeline's own seed is offset by it;
// on a recorded log only the pipeline's seed is offset.
//
// Metrics (per run, engine/study/study_rows.h): ate (m, the aligned ATE
// RMSE), rmse_xy (m) and rmse_yaw (deg) at the ground-truth points,
// cpu_per_update (ms of CPU per filter update), real_time_factor, lost_s
// (time the track was lost), kidnap_recovered (share of kidnaps recovered
// within the deadline), kidnap_time (median s from kidnap to recovery) and
// reloc_false (the share of accepted relocalizations that were wrong).
// Every row holds them all; `metrics` says which the study report plots and
// `objectives` which it optimizes (the Pareto front over two or more).

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/pipeline/registry.h"

namespace locstudio {

enum class SamplingMethod { kGrid, kList, kRandom, kLhs };

struct StudyParameter {
  std::string section;              // "amcl"
  std::string key;                  // "laser_z_hit" (dotted for a nested group)
  std::vector<std::string> values;  // given values (grid, list; random draws among them)
  bool has_range = false;
  double low = 0.0, high = 0.0;  // the range (the field's own when the file gives none)
  int steps = 0;                 // grid: values of the range (0: none given)
  bool log = false;              // spaced / drawn evenly in the logarithm
  bool integer = false;          // the field is an int: values rounded
  long line = 0;

  std::string Name() const { return section + "." + key; }
};

struct StudyObjective {
  std::string metric;
  bool minimize = true;
};

struct Study {
  std::string file;    // absolute path of study.yaml ("" when parsed from text without one)
  std::string sha256;  // of the file's text: shards and merges check it
  std::string name;
  std::vector<std::string> projects;   // absolute paths
  std::vector<std::string> pipelines;  // pipeline names, in every project
  std::vector<std::string> input_set;  // appended to a simulated project's input.set
  SamplingMethod method = SamplingMethod::kGrid;
  int points = 0;  // random, lhs: how many
  std::uint64_t sampling_seed = 1;
  std::vector<StudyParameter> parameters;
  std::vector<int> seeds;
  std::vector<std::string> metrics;
  std::vector<StudyObjective> objectives;
};

// The metric names a row holds, in its column order.
const std::vector<std::string>& StudyMetricNames();
std::string SamplingMethodName(SamplingMethod method);

// Parses `text` (read from `file`, whose folder relative project paths are
// resolved against). Every listed project is loaded to check that it has
// the pipelines and that they have the parameters (their field tables give
// the types and the default ranges).
Expected<Study> ParseStudy(const std::string& text, const std::string& file, const LocalizerRegistry& registry);
Expected<Study> LoadStudy(const std::string& path, const LocalizerRegistry& registry);

// "1-3,7" or a YAML list's items: seeds >= 0 as numbers or ranges.
Expected<std::vector<int>> ParseSeedList(const std::vector<std::string>& items, const std::string& what);

}  // namespace locstudio
