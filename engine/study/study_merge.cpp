#include "engine/study/study_merge.h"

#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "engine/core/file_util.h"
#include "engine/core/sha256.h"
#include "engine/study/study_runner.h"

namespace locstudio {

namespace fs = std::filesystem;

namespace {

Expected<nlohmann::json> ReadManifest(const std::string& dir) {
  const std::string path = (fs::path(dir) / "manifest.json").string();
  LS_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return ParseError(path, 0, "expected a study manifest (a JSON object)");
  for (const char* key : {"study_sha256", "program_version", "git_id", "shard"}) {
    if (!j.contains(key) || !j[key].is_string()) return ParseError(path, 0, std::string("expected \"") + key + "\"");
  }
  return j;
}

}  // namespace

Expected<std::string> StudyFileOf(const std::string& dir) {
  LS_ASSIGN_OR_RETURN(nlohmann::json j, ReadManifest(dir));
  if (!j.contains("study_file") || !j["study_file"].is_string() || j["study_file"].get<std::string>().empty()) {
    return ParseError((fs::path(dir) / "manifest.json").string(), 0, "expected \"study_file\"");
  }
  return j["study_file"].get<std::string>();
}

Expected<StudyMergeSummary> MergeStudyShards(const Study& study, const std::vector<std::string>& dirs,
                                             const std::string& out_dir) {
  if (dirs.empty()) return InvalidArgument("study merge: give the shard folders");
  StudyMergeSummary summary;
  std::string version, git_id;
  std::map<std::string, StudyRow> by_key;
  std::vector<std::string> shards;
  for (const std::string& dir : dirs) {
    LS_ASSIGN_OR_RETURN(nlohmann::json m, ReadManifest(dir));
    LS_ASSIGN_OR_RETURN(std::string copy, ReadFileToString((fs::path(dir) / "study.yaml").string()));
    if (Sha256Hex(copy) != study.sha256 || m["study_sha256"].get<std::string>() != study.sha256) {
      return InvalidArgument(dir + ": the shard ran another study file than " + study.file);
    }
    const std::string v = m["program_version"].get<std::string>(), g = m["git_id"].get<std::string>();
    if (summary.shards == 0) {
      version = v, git_id = g;
    } else if (v != version || g != git_id) {
      return InvalidArgument(dir + ": made by locstudio " + v + " (" + g + "), the other shards by " + version + " (" +
                             git_id + "): results of two programs are not merged");
    }
    shards.push_back(m["shard"].get<std::string>());
    LS_ASSIGN_OR_RETURN(std::vector<StudyRow> rows, ReadStudyRows(dir));
    for (StudyRow& row : rows) {
      auto [it, inserted] = by_key.emplace(row.run_key, row);
      if (inserted) continue;
      std::string why;
      if (!SameResults({it->second}, {row}, &why)) {
        return DataError(dir + ": run " + row.run_key.substr(0, 12) + " has other results than in another shard (" +
                         why + ")");
      }
      ++summary.duplicates;
    }
    ++summary.shards;
  }
  std::vector<StudyRow> rows;
  for (auto& [key, row] : by_key) rows.push_back(std::move(row));
  SortStudyRows(study, rows);
  summary.rows = rows.size();
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return IoError(out_dir + ": cannot create the folder: " + ec.message());
  LS_ASSIGN_OR_RETURN(std::string text, ReadFileToString((fs::path(dirs.front()) / "study.yaml").string()));
  LS_RETURN_IF_ERROR(WriteFileAtomic((fs::path(out_dir) / "study.yaml").string(), text));
  std::string jsonl;
  for (const StudyRow& r : rows) jsonl += StudyRowJson(r) + "\n";
  LS_RETURN_IF_ERROR(WriteFileAtomic((fs::path(out_dir) / "rows.jsonl").string(), jsonl));
  LS_RETURN_IF_ERROR(WriteFileAtomic((fs::path(out_dir) / "results.csv").string(), StudyRowsCsv(study, rows)));
  nlohmann::ordered_json j;
  j["study"] = study.name;
  j["study_file"] = study.file;
  j["study_sha256"] = study.sha256;
  j["program_version"] = version;
  j["git_id"] = git_id;
  j["shard"] = "merged";
  j["merged_shards"] = shards;
  j["merged_from"] = dirs;
  j["rows"] = rows.size();
  j["duplicates"] = summary.duplicates;
  LS_RETURN_IF_ERROR(WriteFileAtomic((fs::path(out_dir) / "manifest.json").string(), j.dump(2) + "\n"));
  return summary;
}

}  // namespace locstudio
