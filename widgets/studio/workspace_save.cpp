// The studio's Save of a project: which files the edits go to, and the one
// commit that writes them (see workspace.h).

#include <algorithm>
#include <filesystem>
#include <set>

#include "engine/core/file_util.h"
#include "engine/io/format.h"
#include "engine/io/nav2_params.h"
#include "engine/project/mask.h"
#include "engine/project/pipeline_run.h"
#include "engine/project/project_save.h"
#include "widgets/studio/workspace.h"

namespace locstudio {

namespace {

namespace fs = std::filesystem;

std::string Normal(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

bool SamePoints(const std::vector<GroundTruthPoint>& a, const std::vector<GroundTruthPoint>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const GroundTruthPoint& x, const GroundTruthPoint& y) {
    return x.name == y.name && x.stamp == y.stamp && x.x_m == y.x_m && x.y_m == y.y_m && x.yaw_rad == y.yaw_rad &&
           x.has_yaw == y.has_yaw;
  });
}

// A part's file: the name a Save gives it, and the file the project names for it now.
struct PartName {
  std::string stem, ext;
  bool image;         // a map YAML with its PGM beside it
  std::string named;  // absolute; empty when the project names none
};

std::string ImageOf(const std::string& yaml) {
  return (fs::path(yaml).parent_path() / fs::path(yaml).stem()).string() + ".pgm";
}

// Where a part goes (see SavePlan in workspace.h).
std::string Target(const Workspace& ws, const PartName& part, const std::set<std::string>& named, bool update) {
  if (update && !part.named.empty() && fs::path(part.named).filename().string().rfind(part.stem, 0) == 0) {
    return part.named;  // the file of an earlier Save, which the project names
  }
  for (int n = 1;; ++n) {
    const std::string stem = n == 1 ? part.stem : part.stem + "_" + std::to_string(n);
    const std::string path = Normal((fs::path(StudioDir(ws)) / (stem + part.ext)).string());
    if (named.count(path) > 0) continue;
    bool free = true;
    for (const std::string& f : {path, part.image ? ImageOf(path) : std::string()}) {
      std::error_code ec;
      free = free && (f.empty() || !fs::exists(f, ec) || Contains(ws.written_files, f));
    }
    if (free) return path;
  }
}

// The project as the plan would commit it, with placeholders for the hashes to come.
Project Planned(const Workspace& ws, const SavePlan& plan) {
  Project next = *ws.project;
  const std::string dir = Normal(StudioDir(ws));
  const auto relative = [&](const std::string& path) { return fs::path(path).lexically_relative(dir).string(); };
  if (!plan.map_yaml.empty()) {
    next.map.file = relative(plan.map_yaml);
    next.map.file_sha256 = "<SHA-256 of the new file>";
    next.map.build.clear();
  }
  if (!plan.mask_yaml.empty()) {
    next.map.mask = relative(plan.mask_yaml);
    next.map.mask_sha256 = "<SHA-256 of the new file>";
  }
  if (!plan.gt_csv.empty()) {
    next.gt_points.file = relative(plan.gt_csv);
    next.gt_points.file_sha256 = "<SHA-256 of the new file>";
    next.gt_points.every_s = 0.0;
  }
  if (!plan.lsmap.empty() && !next.map.file_sha256.empty()) next.map.file_sha256 = "<SHA-256 of the new file>";
  for (std::size_t i = 0; i < plan.pipelines.size() && i < next.pipelines.size(); ++i) {
    next.pipelines[i].params = plan.pipelines[i].params;
    next.pipelines[i].seed = plan.pipelines[i].seed;
  }
  return next;
}

// The project's map is an .lsmap that Save writes into (see SavePlan):
// the map, and the mask and GT points where they are the .lsmap's.
bool PlanLsmapSave(const Workspace& ws, bool update_project, const std::string& map_yaml, SavePlan* plan) {
  const Project& p = *ws.project;
  if (!update_project || !map_yaml.empty() || p.map.file.empty() || !IsLsmapPath(p.map.file) || !ws.session->lsmap()) {
    return false;
  }
  std::error_code ec;
  plan->lsmap_mask = p.map.mask.empty() && !fs::exists(p.MaskPath(), ec);
  plan->lsmap_gt = p.gt_points.file.empty() && !(p.gt_points.every_s > 0);
  const bool edited = !(ws.map == ws.saved_map) || (plan->lsmap_mask && !(ws.mask == ws.saved_mask)) ||
                      (plan->lsmap_gt && !SamePoints(ws.gt_points, ws.saved_gt_points));
  if (edited) plan->lsmap = Normal(p.Resolve(p.map.file));
  return true;
}

}  // namespace

void MarkSaved(Workspace* ws) {
  ws->saved_map = ws->map;
  ws->saved_mask = ws->mask;
  ws->saved_gt_points = ws->gt_points;
}

Expected<SavePlan> PlanSave(const Workspace& ws, bool update_project, const std::vector<PipelineSpec>& pipelines,
                            const std::string& map_yaml) {
  if (!ws.project) return InvalidArgument("no project file to save: the workspace was not opened from one");
  const Project& p = *ws.project;
  const auto named_path = [&](const std::string& path) {
    return path.empty() ? std::string() : Normal(FinalPartPath(p.Resolve(path)));
  };
  const PartName map{"map_edited", ".yaml", true, named_path(p.map.file)};
  const PartName mask{"mask_edited", ".yaml", true, Normal(FinalPartPath(p.MaskPath()))};
  const PartName gt{"gt_points", ".csv", false, named_path(p.gt_points.file)};
  std::set<std::string> named;
  for (const PartName* part : {&map, &mask, &gt}) {
    if (!part->named.empty()) named.insert(part->named);
  }
  SavePlan plan;
  plan.update_project = update_project;
  if (!map_yaml.empty()) {
    plan.map_yaml = Normal(FinalPartPath(map_yaml));
    if (!update_project && named.count(plan.map_yaml) > 0) {
      return InvalidArgument(plan.map_yaml + ": the project uses this file; it is replaced only with the project file");
    }
  }
  const bool into_lsmap = PlanLsmapSave(ws, update_project, map_yaml, &plan);
  if (!into_lsmap && map_yaml.empty() && !(ws.map == ws.saved_map)) {
    plan.map_yaml = Target(ws, map, named, update_project);
  }
  if (!plan.lsmap_mask && !(ws.mask == ws.saved_mask)) plan.mask_yaml = Target(ws, mask, named, update_project);
  if (!plan.lsmap_gt && !SamePoints(ws.gt_points, ws.saved_gt_points))
    plan.gt_csv = Target(ws, gt, named, update_project);
  if (!plan.lsmap.empty()) plan.written.push_back(plan.lsmap);
  for (const std::string* part : {&plan.map_yaml, &plan.mask_yaml, &plan.gt_csv}) {
    if (part->empty()) continue;
    plan.written.push_back(*part);
    if (part != &plan.gt_csv) plan.written.push_back(ImageOf(*part));
  }
  for (const std::string& f : plan.written) {
    std::error_code ec;
    if (fs::exists(f, ec)) plan.replaced.push_back(f);
  }
  if (!update_project) return plan;
  plan.pipelines = pipelines;
  LS_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(ws.project_file, kMaxConfigFileBytes));
  LS_ASSIGN_OR_RETURN(plan.changes, ProjectFileChanges(text, ws.project_file, Planned(ws, plan)));
  return plan;
}

Status SaveProject(Workspace& ws, const SavePlan& plan) {
  if (!ws.project) return InvalidArgument("no project file to save: the workspace was not opened from one");
  ProjectParts parts;
  parts.update_project_file = plan.update_project;
  if (!plan.map_yaml.empty()) {
    parts.map_yaml = plan.map_yaml;
    parts.map = &ws.map;
    parts.map_metadata = ws.map_metadata;
  }
  if (!plan.mask_yaml.empty()) {
    parts.mask_yaml = plan.mask_yaml;
    parts.mask = &ws.mask;
  }
  if (!plan.gt_csv.empty()) {
    parts.gt_csv = plan.gt_csv;
    parts.gt_points = &ws.gt_points;
  }
  if (!plan.lsmap.empty()) {
    // The whole of the .lsmap's parts as they are now (not only what this
    // Save changed: the base is the map as opened, before earlier Saves).
    parts.lsmap.path = plan.lsmap;
    parts.lsmap.base = ws.session->lsmap().get();  // its own keyframes, not a mapping tour's
    parts.lsmap.grid = &ws.map;
    if (plan.lsmap_mask) parts.lsmap.mask = &ws.mask;
    if (plan.lsmap_gt) parts.lsmap.gt_points = &ws.gt_points;
  }
  Project next = *ws.project;
  for (std::size_t i = 0; i < plan.pipelines.size() && i < next.pipelines.size(); ++i) {
    next.pipelines[i].params = plan.pipelines[i].params;
    next.pipelines[i].seed = plan.pipelines[i].seed;
  }
  LS_RETURN_IF_ERROR(SaveProjectWithParts(&next, ws.project_file, parts));
  if (plan.update_project) {
    *ws.project = std::move(next);
    if (!plan.map_yaml.empty()) ws.map_path = plan.map_yaml;
  }
  for (const std::string& f : plan.written) {
    if (!Contains(ws.written_files, f)) ws.written_files.push_back(f);
  }
  MarkSaved(&ws);
  return Status::Ok();
}

Status ExportNav2Params(const Workspace& ws, const PipelineSpec& spec, const std::string& path) {
  if (spec.pipeline != "amcl") {
    return InvalidArgument(spec.name + " is a " + spec.pipeline + " pipeline; nav2 params are amcl's");
  }
  LS_ASSIGN_OR_RETURN(auto factory, MakeConfiguredFactory(ws.session->registry(), spec));
  const std::vector<ConfigView> views = factory->Parameters();
  const auto amcl = std::find_if(views.begin(), views.end(), [](const ConfigView& v) { return v.section() == "amcl"; });
  if (amcl == views.end()) return InvalidArgument(spec.name + ": the pipeline has no amcl section");
  return WriteNav2AmclParams(path, *amcl,
                             {"nav2 amcl parameters of pipeline " + spec.name + " of " + ws.name + " (locstudio)",
                              "Keys that are not nav2_amcl parameters are locstudio's own."});
}

}  // namespace locstudio
