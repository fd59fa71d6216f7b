#pragma once
// Runner: replays a log (a SensorStream, or a SensorLog in memory) through a
// Localizer and collects what the studio and the reports show. Synchronous
// and deterministic; the GUI calls it on a worker thread. What it keeps
// grows with the run only by a pose and a diagnostics entry per step (a
// scan, or a frame for visual localizers; at most particle_snapshots_kept
// snapshots; features per frame when asked), not by the log's events.

#include <memory>
#include <vector>

#include "engine/core/progress.h"
#include "engine/core/trajectory.h"
#include "engine/pipeline/localizer.h"
#include "engine/sensors/sensor_stream.h"

namespace locstudio {

struct RunOptions {
  // Keep a particle snapshot every N laser updates (0 = never).
  int particle_snapshot_every = 10;
  // Largest number of particles kept per snapshot (a stratified subset).
  int particle_snapshot_max = 2000;
  // Most snapshots kept: past it, every other one is dropped and the
  // interval doubles (a one-hour run keeps its memory bounded).
  int particle_snapshots_kept = 256;
  // Keep each step's FrameFeatures (visual localizers), at most this many
  // marks per frame (an even subset), for the studio's camera overlay.
  bool keep_features = false;
  int features_max_per_frame = 400;
};

struct ParticleSnapshot {
  Timestamp stamp = 0;
  std::vector<PoseSample> particles;
};

struct RunTimings {
  double total_s = 0.0;           // wall time of the whole replay
  double cpu_s = 0.0;             // process CPU time of the replay
  double update_median_ms = 0.0;  // median over measurement updates
  double update_p95_ms = 0.0;
  std::size_t updates = 0;
  double log_duration_s = 0.0;
  double real_time_factor = 0.0;  // log duration / wall time
};

struct RunResult {
  std::string pipeline;
  Trajectory trajectory;                     // one pose per step (Localizer::StepKind) once an estimate exists
  std::vector<StepDiagnostics> diagnostics;  // one per step
  std::vector<ParticleSnapshot> snapshots;
  std::vector<FrameFeatures> features;        // RunOptions::keep_features
  std::vector<RelocAttempt> relocalizations;  // Localizer::RelocAttempts at the run's end
  RunTimings timings;
};

Expected<RunResult> RunLocalizer(SensorStream& stream, Localizer& localizer, const InitialPose& initial,
                                 const RunOptions& options = {}, const ProgressFn& progress = {},
                                 const CancelToken& cancel = {});
Expected<RunResult> RunLocalizer(const SensorLog& log, Localizer& localizer, const InitialPose& initial,
                                 const RunOptions& options = {}, const ProgressFn& progress = {},
                                 const CancelToken& cancel = {});

// Diagnostics as CSV (stamp_s, updated, update_time_ms, particles, ess, ...).
std::string DiagnosticsCsv(const std::vector<StepDiagnostics>& diagnostics);

}  // namespace locstudio
