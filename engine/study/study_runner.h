#pragma once
// Runs a study (study_file.h) into an output folder:
//   DIR/study.yaml      the study file's text as run (merges compare it)
//   DIR/manifest.json   study name and SHA-256, program version, shard,
//                       the counts, the times (open, runs, the study's own);
//                       rewritten (atomically) after every run
//   DIR/rows.jsonl      one row per finished run, appended as it ends
//   DIR/results.csv     the rows as a table (study order), written atomically
// A run whose key (StudyRunKey) already has a row in DIR/rows.jsonl is not
// run again: a killed study started again runs only the missing runs, and
// a finished one nothing. Sessions are opened once per (project, seed) of
// a simulated project and once per recorded project, and shared by the
// points; `jobs` worker threads take the runs in order (Session::Run may
// be called concurrently), so at most jobs + 1 sessions are open at once.
// A failed run (bad parameter combination, a pipeline error) is a row with
// ok false and its error; the study goes on.

#include <memory>
#include <string>

#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/pipeline/registry.h"
#include "engine/project/project.h"
#include "engine/study/study_file.h"
#include "engine/study/study_points.h"
#include "engine/study/study_rows.h"

namespace locstudio {

struct StudyRunOptions {
  std::string out_dir;
  int jobs = 1;
  int shard_index = 1, shard_count = 1;  // --shard i/n
};

struct StudySummary {
  std::size_t runs = 0;     // of this shard
  std::size_t skipped = 0;  // already in rows.jsonl
  std::size_t ran = 0;      // run now (failed ones included)
  std::size_t failed = 0;
  double wall_s = 0.0;  // the whole call
  double open_s = 0.0;  // opening sessions (summed over the workers)
  double run_s = 0.0;   // the runs' own wall time (summed over the workers)
  double overhead_s =
      0.0;  // wall_s * jobs - open_s - run_s: the study's own time, CPU-seconds of idle workers included
};

// The key of one run: the program (version, build), the project's files
// (project.yaml, the scenario and the scenarios it is based on, the map
// and its image, the log, the GT points) by their SHA-256, the seed, and
// the pipeline with the point's values as the factory sees them. Computed
// without opening the project, so a resumed study knows what is missing.
Expected<std::string> StudyRunKey(const Project& project, const PipelineSpec& spec, int seed,
                                  const LocalizerRegistry& registry);

// The project and pipeline spec of a run: the point's values over the
// project's spec; the seed and the study's `set` applied as study_file.h says.
struct PreparedRun {
  Project project;
  PipelineSpec spec;
};
Expected<PreparedRun> PrepareStudyRun(const Project& project, const std::string& pipeline, const StudyPoint& point,
                                      int seed, const std::vector<std::string>& study_set = {});

Expected<StudySummary> RunStudy(const Study& study, std::shared_ptr<const LocalizerRegistry> registry,
                                const StudyRunOptions& options, const ProgressFn& progress = {},
                                const CancelToken& cancel = {});

// UTC now as ISO 8601 ("2026-12-24T22:06:41Z"): the manifest's and the
// study report's time stamps.
std::string StudyTimeNow();

// The rows of DIR/rows.jsonl (none when there is no file yet).
Expected<std::vector<StudyRow>> ReadStudyRows(const std::string& dir);

}  // namespace locstudio
