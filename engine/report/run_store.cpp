// Saving and re-reading pipeline runs for `report --reuse`.

#include "engine/report/run_store.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/core/parse.h"
#include "engine/core/published_output.h"
#include "engine/io/trajectory_io.h"
#include "engine/report/reloc_store.h"

namespace locstudio {

namespace {

nlohmann::json ReadJson(const std::string& path) {
  auto text = ReadFileToString(path);
  if (!text.ok()) return nullptr;
  try {
    return nlohmann::json::parse(*text);
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

// run.json's "lost_track": the stretches (seconds from the log's start),
// their sum, the run's length and whether the whole run is lost.
nlohmann::ordered_json LostTrackJson(const LostTrackResult& r) {
  nlohmann::ordered_json stretches = nlohmann::ordered_json::array();
  for (const auto& s : r.stretches) {
    stretches.push_back({{"start_s", StampToSeconds(s.start - r.log_start)},
                         {"end_s", StampToSeconds(s.end - r.log_start)},
                         {"duration_s", s.duration_s()}});
  }
  return {{"lost_s", r.lost_s},
          {"run_s", r.run_s},
          {"lost_scan_share", r.lost_scan_share},
          {"whole_run_lost", r.whole_run_lost},
          {"stretches", stretches}};
}

}  // namespace

Status SaveRun(const std::string& run_dir, const PipelineRun& run, const std::string& run_key) {
  // The run's files are staged and published as one folder: a reader sees
  // the previous run or this one, never a run.json beside another run's
  // trajectory.
  LS_ASSIGN_OR_RETURN(const auto output, PublishedOutput::Begin(run_dir, PublishedOutput::Start::kEmpty));
  const std::string& dir = output->staging();
  LS_RETURN_IF_ERROR(WriteTumTrajectory(dir + "/trajectory.tum", run.run.trajectory));
  LS_RETURN_IF_ERROR(WriteFileAtomic(dir + "/diagnostics.csv", DiagnosticsCsv(run.run.diagnostics)));
  if (run.lost_track) LS_RETURN_IF_ERROR(WriteFileAtomic(dir + "/lost_track.csv", LostTrackCsv(*run.lost_track)));
  LS_RETURN_IF_ERROR(WriteFileAtomic(dir + "/params.yaml", run.params_yaml));
  if (!run.run.relocalizations.empty()) {
    LS_RETURN_IF_ERROR(WriteFileAtomic(dir + "/relocalizations.json", RelocAttemptsJson(run.run.relocalizations)));
  }
  const RunTimings& t = run.run.timings;
  nlohmann::ordered_json j{{"key", run_key},
                           {"name", run.spec.name},
                           {"pipeline", run.spec.pipeline},
                           {"seed", run.spec.seed},
                           {"init", InitialPoseText(run.initial)},
                           {"poses", run.run.trajectory.size()},
                           {"timings",
                            {{"wall_s", t.total_s},
                             {"cpu_s", t.cpu_s},
                             {"updates", t.updates},
                             {"update_median_ms", t.update_median_ms},
                             {"update_p95_ms", t.update_p95_ms},
                             {"log_duration_s", t.log_duration_s},
                             {"real_time_factor", t.real_time_factor}}}};
  if (run.lost_track) j["lost_track"] = LostTrackJson(*run.lost_track);
  LS_RETURN_IF_ERROR(WriteFileAtomic(dir + "/run.json", j.dump(2) + "\n"));
  return output->Publish();
}

std::optional<std::string> StoredRunKey(const std::string& dir) {
  const nlohmann::json j = ReadJson(dir + "/run.json");
  if (!j.is_object() || !j.contains("key") || !j["key"].is_string()) return std::nullopt;
  return j["key"].get<std::string>();
}

Expected<std::vector<StepDiagnostics>> ParseDiagnosticsCsv(const std::string& text, const std::string& file) {
  std::vector<StepDiagnostics> out;
  std::size_t pos = 0;
  long line_no = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    if (++line_no == 1 || line.empty()) continue;
    const auto f = SplitFields(line, ',');
    // 12 fields before the lost-track columns were added, 14 before
    // `weighed`, 15 before the visual-odometry columns, 21 before the
    // consensus filter's.
    if (f.size() != 35 && f.size() != 21 && f.size() != 15 && f.size() != 14 && f.size() != 12) {
      return ParseError(file, line_no, "expected 35 fields, got " + std::to_string(f.size()));
    }
    auto count = [&](std::string_view s) { return s.empty() ? -1 : static_cast<int>(ParseInt(s).value_or(-1)); };
    auto num = [&](std::string_view s) {
      return s.empty() ? StepDiagnostics::kNaN : ParseDouble(s).value_or(StepDiagnostics::kNaN);
    };
    StepDiagnostics d;
    const auto stamp = ParseSeconds(f[0]);
    if (!stamp) return ParseError(file, line_no, "expected a stamp in seconds, got '" + std::string(f[0]) + "'");
    d.stamp = *stamp;
    d.updated = f[1] == "1";
    d.update_time_ms = num(f[2]);
    d.particles = f[3].empty() ? -1 : static_cast<int>(ParseInt(f[3]).value_or(-1));
    d.ess = num(f[4]);
    d.spread_m = num(f[5]);
    const double spread_deg = num(f[6]);
    d.spread_rad = std::isfinite(spread_deg) ? spread_deg * M_PI / 180.0 : spread_deg;
    d.emcl_alpha = num(f[7]);
    d.scan_match_score = num(f[8]);
    d.rank_ratio = num(f[9]);
    d.reset = f[10] == "1";
    d.degenerate = f[11] == "1";
    if (f.size() >= 14) {
      d.map_agreement = num(f[12]);
      d.lost = f[13] == "1";
    }
    if (f.size() >= 15) d.weighed = count(f[14]);
    if (f.size() >= 21) {
      d.features = count(f[15]);
      d.matches = count(f[16]);
      d.inliers = count(f[17]);
      d.ransac_iterations = count(f[18]);
      d.nis = num(f[19]);
      d.tracking_failed = f[20] == "1";
    }
    if (f.size() == 35) {
      d.people = count(f[21]);
      d.consensus_mode = count(f[22]);
      d.flow_direction = count(f[23]);
      d.flow_velocity = num(f[24]);
      d.flow_corrected = f[25] == "1";
      for (std::size_t k = 0; k < d.inputs.size(); ++k) {
        d.inputs[k].x = num(f[26 + 3 * k]);
        d.inputs[k].y = num(f[27 + 3 * k]);
        const double yaw_deg = num(f[28 + 3 * k]);
        d.inputs[k].yaw = std::isfinite(yaw_deg) ? yaw_deg * M_PI / 180.0 : yaw_deg;
      }
    }
    out.push_back(d);
  }
  return out;
}

Expected<PipelineRun> LoadRun(const std::string& dir, const PipelineSpec& spec, const RunInputs& inputs) {
  const nlohmann::json j = ReadJson(dir + "/run.json");
  if (!j.is_object() || !j.contains("timings")) return NotFound(dir + "/run.json: no stored run");
  PipelineRun run;
  run.spec = spec;
  try {
    const auto& t = j["timings"];
    run.run.timings.total_s = t.at("wall_s").get<double>();
    run.run.timings.cpu_s = t.at("cpu_s").get<double>();
    run.run.timings.updates = t.at("updates").get<std::size_t>();
    run.run.timings.update_median_ms = t.at("update_median_ms").get<double>();
    run.run.timings.update_p95_ms = t.at("update_p95_ms").get<double>();
    run.run.timings.log_duration_s = t.at("log_duration_s").get<double>();
    run.run.timings.real_time_factor = t.at("real_time_factor").get<double>();
  } catch (const nlohmann::json::exception& e) {
    return ParseError(dir + "/run.json", 0, std::string("bad timings: ") + e.what());
  }
  const Trajectory no_gt;
  LS_ASSIGN_OR_RETURN(run.initial,
                      ParseInitialPose(spec.init, inputs.ground_truth ? *inputs.ground_truth : no_gt, spec.name));
  LS_ASSIGN_OR_RETURN(run.run.trajectory, ReadTumTrajectory(dir + "/trajectory.tum"));
  run.run.trajectory.name = spec.name;
  run.run.pipeline = spec.name;
  LS_ASSIGN_OR_RETURN(const std::string csv, ReadFileToString(dir + "/diagnostics.csv"));
  LS_ASSIGN_OR_RETURN(run.run.diagnostics, ParseDiagnosticsCsv(csv, dir + "/diagnostics.csv"));
  LS_ASSIGN_OR_RETURN(run.params_yaml, ReadFileToString(dir + "/params.yaml"));
  if (std::filesystem::exists(dir + "/relocalizations.json")) {
    LS_ASSIGN_OR_RETURN(const std::string reloc, ReadFileToString(dir + "/relocalizations.json"));
    LS_ASSIGN_OR_RETURN(run.run.relocalizations, ParseRelocAttemptsJson(reloc, dir + "/relocalizations.json"));
  }
  LS_ASSIGN_OR_RETURN(run.lost_track, LostTrackOf(run, inputs));
  if (inputs.ground_truth != nullptr && !inputs.ground_truth->empty() && !run.run.trajectory.empty()) {
    const bool with_points = inputs.gt_points != nullptr && !inputs.gt_points->empty();
    auto eval =
        Evaluate(*inputs.ground_truth, run.run.trajectory, inputs.evaluation, with_points ? inputs.gt_points : nullptr);
    if (eval.ok()) {
      run.evaluation = std::move(*eval);
    } else {
      run.evaluation_error = eval.status().message();
    }
  }
  return run;
}

}  // namespace locstudio
