#pragma once
// What the study tests share: a short simulated corridor project (amcl and
// the LiDAR odometry, GT points every 2 s) and a study folder written by
// hand with four points' rows whose means, front and best points a test
// can compute on paper:
//   point 0 A: z_hit 0.6, 200 particles, ate 0.5 | 1.5 (mean 1), cpu 5
//   point 1 B: 0.6, 400, ate 2, cpu 1 | 3 (mean 2)
//   point 2 C: 0.9, 200, ate 3, cpu 3   (beaten by B in both)
//   point 3 D: 0.9, 400, ate 0.5, cpu 9 | 11 (mean 10)
// (two seeds each); the front of (min ate, min cpu_per_update) is D, A, B.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/sha256.h"
#include "engine/study/study_rows.h"
#include "tests/testing/test_data.h"

namespace locstudio::testing {

inline std::string StudyProjectYaml(const std::string& source_dir) {
  const std::string scenario = (std::filesystem::path(source_dir) / "projects/static-corridor/scenario.yaml").string();
  return "schema_version: 1\nname: small\ninput:\n  simulate: " + scenario +
         "\n  set: [scenario.duration=4, lidar.beams=90, camera.enabled=false]\n"
         "map: {build: ground_truth}\n"
         "ground_truth_points: {every: 2}\n"
         "pipelines:\n"
         "  - {name: amcl, pipeline: amcl, seed: 3, params: {amcl: {max_particles: 200, min_particles: 100}}}\n"
         "  - {name: odom, pipeline: lidar_odom}\n";
}

inline StudyRow SyntheticStudyRow(int point, int seed, const std::string& z_hit, const std::string& particles,
                                  double ate, double cpu) {
  StudyRow r;
  r.point = point;
  r.project = "project.yaml";
  r.pipeline = "amcl";
  r.seed = seed;
  r.params = {{"amcl.laser_z_hit", z_hit}, {"amcl.max_particles", particles}};
  r.metrics = {{"ate", ate}, {"cpu_per_update", cpu}};
  r.ok = true;
  r.run_key = "k" + std::to_string(point) + "_" + std::to_string(seed);
  return r;
}

inline std::vector<StudyRow> FourSyntheticPoints() {
  return {SyntheticStudyRow(0, 1, "0.6", "200", 0.5, 5), SyntheticStudyRow(0, 2, "0.6", "200", 1.5, 5),
          SyntheticStudyRow(1, 1, "0.6", "400", 2, 1),   SyntheticStudyRow(1, 2, "0.6", "400", 2, 3),
          SyntheticStudyRow(2, 1, "0.9", "200", 3, 3),   SyntheticStudyRow(2, 2, "0.9", "200", 3, 3),
          SyntheticStudyRow(3, 1, "0.9", "400", 0.5, 9), SyntheticStudyRow(3, 2, "0.9", "400", 0.5, 11)};
}

inline const char kSyntheticStudyYaml[] =
    "schema_version: 1\nname: t\nproject: project.yaml\npipelines: [amcl]\n"
    "parameters:\n  amcl.laser_z_hit: {values: [0.6, 0.9]}\n  amcl.max_particles: {values: [200, 400]}\n"
    "seeds: [1, 2]\nmetrics: [ate, cpu_per_update]\nobjectives: [{metric: ate}, {metric: cpu_per_update}]\n";

// dir/project.yaml, dir/study.yaml and the study folder dir/run (its
// study.yaml, manifest.json and the rows of FourSyntheticPoints).
inline void WriteSyntheticStudyFolder(const TempDir& dir, const std::string& source_dir) {
  WriteText(dir.File("project.yaml"), StudyProjectYaml(source_dir));
  const std::string text = kSyntheticStudyYaml;
  WriteText(dir.File("study.yaml"), text);
  std::filesystem::create_directories(dir.File("run"));
  WriteText(dir.File("run/study.yaml"), text);
  WriteText(dir.File("run/manifest.json"),
            "{\"study_file\": \"" + dir.File("study.yaml") + "\", \"study_sha256\": \"" + Sha256Hex(text) +
                "\", \"program_version\": \"x\", \"git_id\": \"y\", \"shard\": \"1/1\"}\n");
  std::string jsonl;
  for (const StudyRow& r : FourSyntheticPoints()) jsonl += StudyRowJson(r) + "\n";
  WriteText(dir.File("run/rows.jsonl"), jsonl);
}

}  // namespace locstudio::testing
