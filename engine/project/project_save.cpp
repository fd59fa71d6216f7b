// Saving a project with its parts as one commit (design in project_save.h).

#include "engine/project/project_save.h"

#include <filesystem>
#include <set>
#include <string_view>

#include "engine/core/check.h"
#include "engine/core/file_util.h"
#include "engine/core/sha256.h"
#include "engine/io/gt_points_io.h"
#include "engine/project/mask.h"
#include "engine/project/project_edit.h"
#include "maps/lsmap_file.h"

namespace locstudio {

namespace {

namespace fs = std::filesystem;

std::string Normal(const std::string& path) {
  return fs::absolute(path.empty() ? fs::path(".") : fs::path(path)).lexically_normal().string();
}

// <stem>.saving<ext> beside `path`.
std::string StagedName(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / (p.stem().string() + ".saving" + p.extension().string())).string();
}

// Where the parts go (absolute; empty = the part is not written).
struct PartPaths {
  std::string map, mask, gt;
  std::vector<const std::string*> All() const { return {&map, &mask, &gt}; }
};

struct PartHashes {
  std::string map, mask, gt;
  std::string lsmap;  // the .lsmap written into, when the project hashes it
};

// The part files the project, as committed, uses (absolute, normalized).
std::set<std::string> CommittedParts(const Project& p) {
  std::set<std::string> out{Normal(p.MaskPath())};
  if (!p.map.file.empty()) out.insert(Normal(p.Resolve(p.map.file)));
  if (!p.gt_points.file.empty()) out.insert(Normal(p.Resolve(p.gt_points.file)));
  return out;
}

Expected<std::string> FileSha256(const std::string& path) {
  LS_ASSIGN_OR_RETURN(const std::string bytes, ReadFileToString(path));
  return Sha256Hex(bytes);
}

Expected<PartHashes> WriteParts(const ProjectParts& parts, const PartPaths& at) {
  PartHashes h;
  if (!at.map.empty()) {
    MapServerMetadata md = parts.map_metadata;
    md.image = fs::path(at.map).stem().string() + ".pgm";
    LS_RETURN_IF_ERROR(WriteMapServerMap(at.map, *parts.map, md));
    LS_ASSIGN_OR_RETURN(h.map, FileSha256(at.map));
  }
  if (!at.mask.empty()) {
    LS_RETURN_IF_ERROR(WriteMask(at.mask, *parts.mask));
    LS_ASSIGN_OR_RETURN(h.mask, FileSha256(at.mask));
  }
  if (!at.gt.empty()) {
    LS_RETURN_IF_ERROR(WriteGtPointsCsv(at.gt, *parts.gt_points));
    LS_ASSIGN_OR_RETURN(h.gt, FileSha256(at.gt));
  }
  return h;
}

// `next` to `project_file`: the file's own text edited in Save's keys, or,
// for a new file, the whole project.
Status WriteProjectFile(const Project& next, const std::string& project_file) {
  std::error_code ec;
  if (!fs::exists(project_file, ec)) return next.Save(project_file);
  LS_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(project_file, kMaxConfigFileBytes));
  LS_ASSIGN_OR_RETURN(const std::string edited, EditProjectText(text, project_file, next));
  if (edited == text) return Status::Ok();
  return WriteFileAtomic(project_file, edited);
}

// Writes the project file naming the parts at `at` with their hashes: the
// commit. `*project` becomes what was written.
Status Commit(Project* project, const std::string& project_file, const std::string& dir, const PartPaths& at,
              const PartHashes& h) {
  Project next = *project;
  const auto relative = [&](const std::string& path) {
    const fs::path r = fs::path(path).lexically_relative(dir);
    return r.empty() ? path : r.string();
  };
  if (!at.map.empty()) {
    next.map.file = relative(at.map);
    next.map.file_sha256 = h.map;
    next.map.build.clear();
  }
  if (!at.mask.empty()) {
    next.map.mask = relative(at.mask);
    next.map.mask_sha256 = h.mask;
  }
  if (!at.gt.empty()) {
    next.gt_points.file = relative(at.gt);
    next.gt_points.file_sha256 = h.gt;
    next.gt_points.every_s = 0.0;
  }
  if (!h.lsmap.empty()) next.map.file_sha256 = h.lsmap;
  LS_RETURN_IF_ERROR(WriteProjectFile(next, project_file));
  *project = std::move(next);
  return Status::Ok();
}

// The staged files of the parts at `at` (what the two-commit save, or a
// killed one, leaves beside them), removed once the project names `at`.
void RemoveStaged(const PartPaths& at) {
  std::error_code ec;
  for (const std::string* path : at.All()) {
    if (path->empty()) continue;
    const fs::path staged(StagedName(*path));
    fs::remove(staged, ec);
    if (path != &at.gt) {  // the map YAMLs' images (engine/io/map_publish.h)
      fs::remove(staged.parent_path() / (staged.stem().string() + ".pgm"), ec);
      fs::remove(staged.parent_path() / (staged.stem().string() + ".next.pgm"), ec);
    }
  }
}

// The edits into the project's .lsmap (see the header comment); the new
// map's hash when the project hashes it (for the last commit), else "".
Expected<std::string> SaveIntoLsmap(Project* project, const std::string& project_file, const LsmapEdits& e) {
  LS_CHECK(e.base != nullptr) << "LsmapEdits without the map as opened";
  if (project->map.file.empty() || Normal(project->Resolve(project->map.file)) != Normal(e.path)) {
    return InvalidArgument(e.path + ": not the project's map (map.file); edits go into the map the project names");
  }
  HybridMap next = *e.base;
  if (e.grid != nullptr) next.grids[kLocalizationGrid] = *e.grid;
  if (e.mask != nullptr) {
    if (MaskedCellCount(*e.mask) == 0) {
      next.annotations.mask.reset();
    } else {
      next.annotations.mask = *e.mask;
    }
  }
  if (e.gt_points != nullptr) next.annotations.gt_points = *e.gt_points;
  const bool hashed = !project->map.file_sha256.empty();
  if (hashed) {
    Project unhashed = *project;
    unhashed.map.file_sha256.clear();
    LS_RETURN_IF_ERROR(WriteProjectFile(unhashed, project_file));
    *project = std::move(unhashed);
  }
  LS_RETURN_IF_ERROR(WriteLsmap(e.path, next));
  if (!hashed) return std::string();
  return FileSha256(e.path);
}

}  // namespace

std::string FinalPartPath(const std::string& path) {
  const fs::path p(path);
  const std::string stem = p.stem().string();
  constexpr std::string_view kStaged = ".saving";
  if (stem.size() <= kStaged.size() || stem.compare(stem.size() - kStaged.size(), kStaged.size(), kStaged) != 0) {
    return path;
  }
  return (p.parent_path() / (stem.substr(0, stem.size() - kStaged.size()) + p.extension().string())).string();
}

Status SaveProjectWithParts(Project* project, const std::string& project_file, const ProjectParts& parts) {
  const std::string dir = Normal(fs::path(project_file).parent_path().string());
  if (Normal(project->base_dir) != dir) {
    return InvalidArgument(project_file + ": the project's paths are relative to " + project->base_dir +
                           ", not to the project file's folder");
  }
  PartPaths final_at;
  if (!parts.map_yaml.empty() && parts.map != nullptr) final_at.map = Normal(parts.map_yaml);
  if (!parts.mask_yaml.empty() && parts.mask != nullptr) final_at.mask = Normal(parts.mask_yaml);
  if (!parts.gt_csv.empty() && parts.gt_points != nullptr) final_at.gt = Normal(parts.gt_csv);
  const std::set<std::string> committed = CommittedParts(*project);
  std::string lsmap_hash;
  if (!parts.lsmap.path.empty()) {
    if (!parts.update_project_file) {
      return InvalidArgument(parts.lsmap.path +
                             ": the project uses this map; it is written only with the project file");
    }
    LS_ASSIGN_OR_RETURN(lsmap_hash, SaveIntoLsmap(project, project_file, parts.lsmap));
  }
  if (!parts.update_project_file) {
    for (const std::string* path : final_at.All()) {
      if (committed.count(*path) > 0) {
        return InvalidArgument(*path + ": the project uses this file; it is replaced only with the project file");
      }
    }
    return WriteParts(parts, final_at).status();
  }
  bool staged = false;
  for (const std::string* path : final_at.All()) staged = staged || committed.count(*path) > 0;
  if (staged) {
    // The current version uses a final path: commit the new one under the
    // staged names first.
    PartPaths staged_at;
    for (auto [from, to] : {std::pair{&final_at.map, &staged_at.map}, std::pair{&final_at.mask, &staged_at.mask},
                            std::pair{&final_at.gt, &staged_at.gt}}) {
      if (from->empty()) continue;
      *to = StagedName(*from);
      if (committed.count(*to) > 0) {
        return InvalidArgument(project_file + ": the project names both " + *from + " and " + *to +
                               "; save it under another name");
      }
    }
    LS_ASSIGN_OR_RETURN(PartHashes h, WriteParts(parts, staged_at));
    h.lsmap = lsmap_hash;
    LS_RETURN_IF_ERROR(Commit(project, project_file, dir, staged_at, h));
  }
  LS_ASSIGN_OR_RETURN(PartHashes h, WriteParts(parts, final_at));
  h.lsmap = lsmap_hash;
  LS_RETURN_IF_ERROR(Commit(project, project_file, dir, final_at, h));
  RemoveStaged(final_at);
  return Status::Ok();
}

}  // namespace locstudio
