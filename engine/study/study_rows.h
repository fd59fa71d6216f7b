#pragma once
// A study's results: one row per run (study_points.h), appended to
// rows.jsonl in the study's output folder as each run ends, so that a
// killed study keeps what it finished and resumes from it; results.csv is
// the same rows as a table, rewritten atomically. Columns: point, project,
// pipeline, seed, each varied parameter, each metric (StudyMetricNames;
// empty where a run has none), ok, error, run_key.
//
// Two runs of one key give the same accuracy metrics bit for bit (one run
// path); the timing metrics (cpu_per_update, real_time_factor) and the
// run's wall time differ from run to run, and SameResults leaves them out.

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/status.h"
#include "engine/study/study_file.h"

namespace locstudio {

struct StudyRow {
  int point = 0;
  std::string project;  // the project's file name relative to the study file's folder
  std::string pipeline;
  int seed = 0;
  std::vector<std::pair<std::string, std::string>> params;  // the point's values
  std::map<std::string, double> metrics;                    // by StudyMetricNames; absent: none
  bool ok = false;
  std::string error;
  std::string run_key;
  double wall_s = 0.0;  // the run's wall time (open excluded)

  double Metric(const std::string& name) const;  // NaN when absent
};

bool IsTimingMetric(const std::string& name);

std::string StudyRowJson(const StudyRow& row);  // one line, no newline
// rows.jsonl's text: the rows of its complete lines (a last line cut short
// by a kill is dropped, with its line number in *dropped_line). A
// malformed complete line is an error naming file:line.
Expected<std::vector<StudyRow>> ParseStudyRows(const std::string& text, const std::string& file,
                                               long* dropped_line = nullptr);
// The rows as results.csv (params and metrics columns from `study`).
std::string StudyRowsCsv(const Study& study, const std::vector<StudyRow>& rows);

// Rows in the study's order of runs: project, seed, point, pipeline.
void SortStudyRows(const Study& study, std::vector<StudyRow>& rows);
// Equal rows in equal order, the timing metrics and wall times left out;
// *difference says where they first differ.
bool SameResults(const std::vector<StudyRow>& a, const std::vector<StudyRow>& b, std::string* difference = nullptr);

}  // namespace locstudio
