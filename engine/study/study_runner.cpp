#include "engine/study/study_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "engine/core/file_util.h"
#include "engine/core/sha256.h"
#include "engine/eval/kidnap_eval.h"
#include "engine/project/pipeline_run.h"
#include "engine/project/session.h"
#include "engine/report/manifest.h"
#include "engine/study/study_run_key.h"

namespace locstudio {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double ElapsedSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The metrics of study_file.h from one run.
void MetricsOf(const Session& session, const PipelineRun& run, StudyRow& row) {
  const RunTimings& t = run.run.timings;
  if (t.updates > 0) row.metrics["cpu_per_update"] = 1000.0 * t.cpu_s / static_cast<double>(t.updates);
  row.metrics["real_time_factor"] = t.real_time_factor;
  if (run.evaluation) {
    row.metrics["ate"] = run.evaluation->ate.translation_m.rmse;
    if (run.evaluation->gt_points && run.evaluation->gt_points->matched > 0) {
      row.metrics["rmse_xy"] = run.evaluation->gt_points->rmse_xy_m;
      row.metrics["rmse_yaw"] = run.evaluation->gt_points->rmse_yaw_deg;
    }
  }
  if (run.lost_track) row.metrics["lost_s"] = run.lost_track->lost_s;
  const Trajectory& gt = session.ground_truth();
  if (!session.kidnaps().empty() && !gt.empty() && !run.run.trajectory.empty()) {
    std::vector<RelocEventRecord> attempts;
    for (const RelocAttempt& a : run.run.relocalizations) attempts.push_back({a.stamp, a.accepted, a.pose});
    const KidnapEvaluation k = EvaluateKidnaps(gt, run.run.trajectory, session.kidnaps(), attempts);
    std::vector<double> times;
    for (const KidnapOutcome& o : k.kidnaps) {
      if (o.recovered) times.push_back(o.recovery_s);
    }
    row.metrics["kidnap_recovered"] =
        static_cast<double>(k.true_positives()) / static_cast<double>(std::max<std::size_t>(k.kidnaps.size(), 1));
    if (!times.empty()) row.metrics["kidnap_time"] = Median(times);
    if (k.accepted > 0) {
      row.metrics["reloc_false"] = static_cast<double>(k.false_relocalizations) / static_cast<double>(k.accepted);
    }
  }
}

// One (project, seed) group of runs sharing a session; a recorded project
// has one group whatever the seeds.
struct Group {
  int project = 0;
  int seed = 0;                   // the simulation's seed (simulated projects)
  std::vector<std::size_t> runs;  // indices into the work list
};

// The sessions of the groups, opened by the first worker that needs one
// and dropped when the group's last run ends.
class SessionPool {
 public:
  SessionPool(std::shared_ptr<const LocalizerRegistry> registry, const CancelToken& cancel)
      : registry_(std::move(registry)), cancel_(cancel) {}

  struct Opened {
    std::shared_ptr<const Session> session;
    Status status;
    double open_s = 0.0;
  };

  Opened Get(const Group& g, std::size_t group_index, const Project& project) {
    std::shared_future<Opened> f;
    bool opener = false;
    {
      std::lock_guard<std::mutex> lock(mu_);
      auto it = open_.find(group_index);
      if (it == open_.end()) {
        std::promise<Opened> promise;
        f = promise.get_future().share();
        open_.emplace(group_index, Entry{f, std::move(promise), g.runs.size()});
        opener = true;
      } else {
        f = it->second.future;
      }
    }
    if (opener) {
      const auto t0 = Clock::now();
      Opened o;
      auto s = Session::Open(project, registry_, {.stream_log = true}, {}, cancel_);
      if (s.ok()) {
        o.session = std::shared_ptr<const Session>(std::move(*s));
      } else {
        o.status = s.status();
      }
      o.open_s = ElapsedSince(t0);
      std::lock_guard<std::mutex> lock(mu_);
      open_.at(group_index).promise.set_value(o);
      Opened mine = o;
      return mine;
    }
    Opened o = f.get();
    o.open_s = 0.0;  // counted once, by the opener
    return o;
  }

  // A run of the group ended: the session goes with the group's last one.
  void Done(std::size_t group_index) {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = open_.find(group_index);
    if (it != open_.end() && --it->second.remaining == 0) open_.erase(it);
  }

 private:
  struct Entry {
    std::shared_future<Opened> future;
    std::promise<Opened> promise;
    std::size_t remaining = 0;
  };
  std::shared_ptr<const LocalizerRegistry> registry_;
  CancelToken cancel_;
  std::mutex mu_;
  std::map<std::size_t, Entry> open_;
};

struct Work {
  StudyRun run;
  std::size_t group = 0;
  std::string key;
  PreparedRun prepared;
};

// Appends rows to rows.jsonl, one flushed line each, under a lock.
class RowWriter {
 public:
  explicit RowWriter(const std::string& path) : out_(path, std::ios::app | std::ios::binary) {}
  bool ok() const { return out_.good(); }
  Status Append(const StudyRow& row) {
    std::lock_guard<std::mutex> lock(mu_);
    out_ << StudyRowJson(row) << '\n';
    out_.flush();
    if (!out_.good()) return IoError("rows.jsonl: write failed");
    rows_.push_back(row);
    return Status::Ok();
  }
  std::vector<StudyRow> rows() {
    std::lock_guard<std::mutex> lock(mu_);
    return rows_;
  }

 private:
  std::mutex mu_;
  std::ofstream out_;
  std::vector<StudyRow> rows_;
};

std::string ProjectLabel(const Study& study, std::size_t i) {
  const fs::path base = fs::path(study.file).parent_path();
  return study.file.empty() ? study.projects[i] : fs::path(study.projects[i]).lexically_relative(base).string();
}

Status WriteManifest(const Study& study, const StudyRunOptions& o, const StudySummary& s, std::size_t points,
                     const std::string& started, bool finished) {
  nlohmann::ordered_json j;
  j["study"] = study.name;
  j["study_file"] = study.file;
  j["study_sha256"] = study.sha256;
  j["program_version"] = ProgramVersion();
  j["git_id"] = GitBuildId();
  j["shard"] = std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count);
  j["jobs"] = o.jobs;
  j["points"] = points;
  j["runs"] = s.runs;
  j["skipped"] = s.skipped;
  j["ran"] = s.ran;
  j["failed"] = s.failed;
  j["started"] = started;
  j["finished"] = finished ? StudyTimeNow() : "";
  j["wall_s"] = s.wall_s;
  j["open_s"] = s.open_s;
  j["run_s"] = s.run_s;
  j["overhead_s"] = s.overhead_s;
  return WriteFileAtomic((fs::path(o.out_dir) / "manifest.json").string(), j.dump(2) + "\n");
}

}  // namespace

std::string StudyTimeNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

Expected<PreparedRun> PrepareStudyRun(const Project& project, const std::string& pipeline, const StudyPoint& point,
                                      int seed, const std::vector<std::string>& study_set) {
  const int index = project.FindPipeline(pipeline);
  if (index < 0) return InvalidArgument("study: the project has no pipeline '" + pipeline + "'");
  PreparedRun r{project, project.pipelines[static_cast<std::size_t>(index)]};
  if (!project.input.simulate.empty()) {
    r.project.input.seed = seed;
    r.project.input.set.insert(r.project.input.set.end(), study_set.begin(), study_set.end());
  }
  r.spec.seed += static_cast<std::uint64_t>(seed);
  for (const auto& [name, value] : point.values) {
    const auto dot = name.find('.');
    r.spec.Set(name.substr(0, dot), name.substr(dot + 1), value);
  }
  return r;
}

Expected<std::vector<StudyRow>> ReadStudyRows(const std::string& dir) {
  const std::string path = (fs::path(dir) / "rows.jsonl").string();
  if (!fs::exists(path)) return std::vector<StudyRow>{};
  LS_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseStudyRows(text, path);
}

namespace {

// The output folder made, with the study file's copy; a folder of another
// study (or of this one edited) is not resumed into.
Status PrepareFolder(const Study& study, const std::string& dir) {
  if (dir.empty()) return InvalidArgument("study: no output folder");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return IoError(dir + ": cannot create the folder: " + ec.message());
  const std::string copy = (fs::path(dir) / "study.yaml").string();
  if (fs::exists(copy)) {
    LS_ASSIGN_OR_RETURN(std::string old, ReadFileToString(copy));
    if (Sha256Hex(old) != study.sha256) {
      return InvalidArgument(dir +
                             " holds the results of another study file (study.yaml differs); give another "
                             "--out or remove it");
    }
  } else if (!study.file.empty()) {
    LS_ASSIGN_OR_RETURN(std::string text, ReadFileToString(study.file));
    LS_RETURN_IF_ERROR(WriteFileAtomic(copy, text));
  }
  return Status::Ok();
}

// A row cut short by a kill (rows.jsonl not ending in a newline) is
// dropped before rows are appended after it.
Status DropCutRow(const std::string& dir) {
  const std::string path = (fs::path(dir) / "rows.jsonl").string();
  if (!fs::exists(path)) return Status::Ok();
  LS_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  if (text.empty() || text.back() == '\n') return Status::Ok();
  const std::size_t end = text.rfind('\n');
  return WriteFileAtomic(path, end == std::string::npos ? std::string() : text.substr(0, end + 1));
}

// The shard's work in study order, each with its key and group; the keys
// already in `done` are left out (counted in *skipped).
Expected<std::vector<Work>> PlanWork(const Study& study, const std::vector<Project>& projects,
                                     const std::vector<StudyPoint>& points, const StudyRunOptions& o,
                                     const LocalizerRegistry& registry, const std::set<std::string>& done,
                                     std::vector<Group>& groups, StudySummary& summary) {
  std::vector<Work> work;
  std::map<std::pair<int, int>, std::size_t> group_of;
  std::map<std::pair<int, int>, std::string> files_of;  // a log's hash once, not once per run
  for (const StudyRun& run : StudyRuns(study, points)) {
    if (!InShard(run.point, o.shard_index, o.shard_count)) continue;
    ++summary.runs;
    const Project& project = projects[static_cast<std::size_t>(run.project)];
    LS_ASSIGN_OR_RETURN(
        PreparedRun prepared,
        PrepareStudyRun(project, run.pipeline, points[static_cast<std::size_t>(run.point)], run.seed, study.input_set));
    const bool simulated = !project.input.simulate.empty();
    const std::pair<int, int> gk(run.project, simulated ? run.seed : -1);
    auto files = files_of.find(gk);
    if (files == files_of.end()) {
      LS_ASSIGN_OR_RETURN(std::string hashed, StudyProjectFilesKey(prepared.project));
      files = files_of.emplace(gk, std::move(hashed)).first;
    }
    LS_ASSIGN_OR_RETURN(std::string key, StudyRunKeyOfFiles(files->second, prepared.spec, run.seed, registry));
    if (done.count(key) != 0) {
      ++summary.skipped;
      continue;
    }
    auto [it, inserted] = group_of.emplace(gk, groups.size());
    if (inserted) groups.push_back({run.project, run.seed, {}});
    groups[it->second].runs.push_back(work.size());
    work.push_back({run, it->second, std::move(key), std::move(prepared)});
  }
  return work;
}

StudyRow RunOne(const Study& study, const Work& w, const std::vector<StudyPoint>& points, SessionPool& pool,
                const Group& group, std::atomic<double>& open_s, std::atomic<double>& run_s,
                const CancelToken& cancel) {
  StudyRow row;
  row.point = w.run.point;
  row.project = ProjectLabel(study, static_cast<std::size_t>(w.run.project));
  row.pipeline = w.run.pipeline;
  row.seed = w.run.seed;
  row.params = points[static_cast<std::size_t>(w.run.point)].values;
  row.run_key = w.key;
  const SessionPool::Opened opened = pool.Get(group, w.group, w.prepared.project);
  open_s.fetch_add(opened.open_s);
  if (!opened.status.ok()) {
    row.error = "opening the project: " + opened.status.message();
    return row;
  }
  const auto t0 = Clock::now();
  auto run = opened.session->Run(w.prepared.spec, {}, {}, cancel);
  row.wall_s = ElapsedSince(t0);
  run_s.fetch_add(row.wall_s);
  if (!run.ok()) {
    row.error = run.status().message();
    return row;
  }
  MetricsOf(*opened.session, **run, row);
  row.ok = true;
  if (!(*run)->evaluation) row.error = (*run)->evaluation_error.empty() ? "not evaluated" : (*run)->evaluation_error;
  return row;
}

}  // namespace

Expected<StudySummary> RunStudy(const Study& study, std::shared_ptr<const LocalizerRegistry> registry,
                                const StudyRunOptions& o, const ProgressFn& progress, const CancelToken& cancel) {
  const auto t0 = Clock::now();
  const std::string started = StudyTimeNow();
  if (o.jobs < 1) return InvalidArgument("--jobs: expected 1 or more");
  LS_RETURN_IF_ERROR(PrepareFolder(study, o.out_dir));
  LS_ASSIGN_OR_RETURN(std::vector<StudyPoint> points, MakeStudyPoints(study));
  std::vector<Project> projects;
  for (const std::string& path : study.projects) {
    LS_ASSIGN_OR_RETURN(Project p, Project::Load(path, *registry));
    projects.push_back(std::move(p));
  }
  LS_RETURN_IF_ERROR(DropCutRow(o.out_dir));
  LS_ASSIGN_OR_RETURN(std::vector<StudyRow> previous, ReadStudyRows(o.out_dir));
  std::set<std::string> done;
  for (const StudyRow& r : previous) done.insert(r.run_key);
  StudySummary summary;
  std::vector<Group> groups;
  LS_ASSIGN_OR_RETURN(std::vector<Work> work, PlanWork(study, projects, points, o, *registry, done, groups, summary));
  LS_RETURN_IF_ERROR(WriteManifest(study, o, summary, points.size(), started, false));

  RowWriter writer((fs::path(o.out_dir) / "rows.jsonl").string());
  if (!writer.ok()) return IoError(o.out_dir + "/rows.jsonl: cannot open for appending");
  SessionPool pool(registry, cancel);
  std::atomic<std::size_t> next{0}, finished{0}, failed{0};
  std::atomic<double> open_s{0.0}, run_s{0.0};
  std::mutex status_mu;
  Status write_status;
  const auto worker = [&] {
    for (std::size_t i = next++; i < work.size() && !cancel.cancelled(); i = next++) {
      const Work& w = work[i];
      StudyRow row = RunOne(study, w, points, pool, groups[w.group], open_s, run_s, cancel);
      pool.Done(w.group);
      if (cancel.cancelled() && !row.ok) break;  // a run cut short is no result
      if (!row.ok) ++failed;
      if (Status s = writer.Append(row); !s.ok()) {
        std::lock_guard<std::mutex> lock(status_mu);
        write_status = s;
        cancel.Cancel();
      }
      const std::size_t n = ++finished;
      {  // the manifest follows the rows: how far the study is, for whoever watches the folder
        std::lock_guard<std::mutex> lock(status_mu);
        StudySummary now = summary;
        now.ran = finished.load(), now.failed = failed.load();
        now.wall_s = ElapsedSince(t0);
        if (Status m = WriteManifest(study, o, now, points.size(), started, false); !m.ok() && write_status.ok()) {
          write_status = m;
          cancel.Cancel();
        }
      }
      ReportProgress(progress, static_cast<double>(n) / static_cast<double>(std::max<std::size_t>(work.size(), 1)),
                     "run " + std::to_string(n) + "/" + std::to_string(work.size()));
    }
  };
  const int workers = std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(work.size(), 1)));
  std::vector<std::thread> threads;
  for (int j = 1; j < workers; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  LS_RETURN_IF_ERROR(write_status);

  summary.ran = finished.load();
  summary.failed = failed.load();
  summary.open_s = open_s.load();
  summary.run_s = run_s.load();
  summary.wall_s = ElapsedSince(t0);
  summary.overhead_s = std::max(0.0, summary.wall_s * workers - summary.open_s - summary.run_s);
  std::vector<StudyRow> rows = previous;
  for (StudyRow& r : writer.rows()) rows.push_back(std::move(r));
  SortStudyRows(study, rows);
  LS_RETURN_IF_ERROR(WriteFileAtomic((fs::path(o.out_dir) / "results.csv").string(), StudyRowsCsv(study, rows)));
  const bool complete = !cancel.cancelled() && summary.skipped + summary.ran == summary.runs;
  LS_RETURN_IF_ERROR(WriteManifest(study, o, summary, points.size(), started, complete));
  if (cancel.cancelled()) return Cancelled("study: cancelled; " + std::to_string(summary.ran) + " runs written");
  return summary;
}

}  // namespace locstudio
