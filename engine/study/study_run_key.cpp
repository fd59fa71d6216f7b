#include "engine/study/study_run_key.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

#include "engine/core/config_io.h"
#include "engine/core/file_util.h"
#include "engine/core/sha256.h"
#include "engine/io/map_server.h"
#include "engine/report/manifest.h"

namespace locstudio {

namespace fs = std::filesystem;

namespace {

Expected<std::string> FileSha(const std::string& path, const std::string& role) {
  auto text = ReadFileToString(path);
  if (!text.ok()) return Status(text.status().code(), role + ": " + text.status().message());
  return Sha256Hex(*text);
}

// The scenario file and the ones it is based on (`base:`, relative to the
// file that names it), each hashed.
Status AddScenarioChain(const std::string& scenario, std::string& key) {
  std::string path = scenario;
  std::set<std::string> seen;
  while (!path.empty() && seen.insert(path).second) {
    LS_ASSIGN_OR_RETURN(std::string sha, FileSha(path, "scenario"));
    key += "scenario " + sha + "\n";
    std::string base;
    try {
      const YAML::Node root = YAML::LoadFile(path);
      if (root.IsMap() && root["base"] && root["base"].IsScalar()) base = root["base"].Scalar();
    } catch (const YAML::Exception&) {
      // Session::Open reports a malformed scenario with its line; the key needs only the bytes.
    }
    if (base.empty()) break;
    const fs::path b(base);
    path = b.is_absolute() ? b.string() : (fs::path(path).parent_path() / b).lexically_normal().string();
  }
  return Status::Ok();
}

}  // namespace

Expected<std::string> StudyProjectFilesKey(const Project& p) {
  std::string key;
  if (!p.source_file.empty()) {
    LS_ASSIGN_OR_RETURN(std::string sha, FileSha(p.source_file, "project"));
    key += "project " + sha + "\n";
  }
  if (!p.input.simulate.empty()) {
    LS_RETURN_IF_ERROR(AddScenarioChain(p.Resolve(p.input.simulate), key));
    key += "seed " + std::to_string(p.input.seed) + "\n";
    for (const std::string& s : p.input.set) key += "set " + s + "\n";
  } else {
    LS_ASSIGN_OR_RETURN(std::string sha, FileSha(p.Resolve(p.input.log), "log"));
    key += "log " + sha + "\n";
  }
  if (!p.map.file.empty()) {
    const std::string yaml = p.Resolve(p.map.file);
    LS_ASSIGN_OR_RETURN(std::string sha, FileSha(yaml, "map"));
    key += "map " + sha + "\n";
    MapServerMetadata meta;
    if (ReadMapServerMap(yaml, &meta).ok() && !meta.image.empty()) {
      const fs::path image =
          fs::path(meta.image).is_absolute() ? fs::path(meta.image) : fs::path(yaml).parent_path() / meta.image;
      LS_ASSIGN_OR_RETURN(std::string image_sha, FileSha(image.string(), "map image"));
      key += "map image " + image_sha + "\n";
    }
  }
  if (const std::string mask = p.MaskPath(); !mask.empty() && fs::exists(mask)) {
    LS_ASSIGN_OR_RETURN(std::string sha, FileSha(mask, "mask"));
    key += "mask " + sha + "\n";
  }
  if (!p.gt_points.file.empty()) {
    LS_ASSIGN_OR_RETURN(std::string sha, FileSha(p.Resolve(p.gt_points.file), "gt points"));
    key += "gt points " + sha + "\n";
  }
  return key;
}

Expected<std::string> StudyRunKeyOfFiles(const std::string& files, const PipelineSpec& spec, int seed,
                                         const LocalizerRegistry& registry) {
  LS_ASSIGN_OR_RETURN(auto factory, MakeConfiguredFactory(registry, spec));
  const std::string text = "locstudio study run v1\n" + ProgramVersion() + "\n" + GitBuildId() + "\n" + files +
                           "study seed " + std::to_string(seed) + "\n" + spec.pipeline + "\nseed " +
                           std::to_string(spec.seed) + "\ninit " + spec.init + "\n" +
                           ConfigToYaml(factory->Parameters(), false);
  return Sha256Hex(text);
}

Expected<std::string> StudyRunKey(const Project& project, const PipelineSpec& spec, int seed,
                                  const LocalizerRegistry& registry) {
  LS_ASSIGN_OR_RETURN(std::string files, StudyProjectFilesKey(project));
  return StudyRunKeyOfFiles(files, spec, seed, registry);
}

}  // namespace locstudio
