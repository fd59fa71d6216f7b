#pragma once
// A pipeline run on disk inside a report folder (runs/<name>/): the
// trajectory (TUM), the per-scan diagnostics (CSV), the parameters as run,
// run.json (key, initial pose, timings, lost track), lost_track.csv and,
// for a relocalizing run, relocalizations.json (reloc_store.h).
// `report --reuse` reads a run back instead of running it when its key (the
// hash of everything the run depends on) is unchanged; the evaluation and
// the lost-track detection are then recomputed.

#include <optional>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/project/pipeline_run.h"

namespace locstudio {

Status SaveRun(const std::string& dir, const PipelineRun& run, const std::string& run_key);
// The key stored in dir/run.json, or nullopt when there is none.
std::optional<std::string> StoredRunKey(const std::string& dir);
// Reads the run back (without particle snapshots) and evaluates it on `inputs`.
Expected<PipelineRun> LoadRun(const std::string& dir, const PipelineSpec& spec, const RunInputs& inputs);

// Parses DiagnosticsCsv (engine/pipeline/runner.h) output.
Expected<std::vector<StepDiagnostics>> ParseDiagnosticsCsv(const std::string& text, const std::string& file);

}  // namespace locstudio
