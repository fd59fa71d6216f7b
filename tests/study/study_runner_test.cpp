// A study run end to end on a short simulated corridor: rows for every
// run, the same rows with --jobs 2 and from two shards merged, a resume
// that runs only what a kill left missing (a row cut short included), and
// the folder of another study refused.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "engine/core/file_util.h"
#include "engine/study/study_analysis.h"
#include "engine/study/study_merge.h"
#include "engine/study/study_runner.h"
#include "tests/study/study_fixture.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

std::string ProjectYaml() { return testing::StudyProjectYaml(LOCSTUDIO_STUDY_TEST_SOURCE_DIR); }

constexpr char kStudy[] =
    "schema_version: 1\nname: small-study\nproject: project.yaml\npipelines: [amcl]\n"
    "parameters:\n  amcl.laser_z_hit: {values: [0.6, 0.95]}\n  amcl.alpha1: {range: [0.05, 0.4], steps: 2}\n"
    "seeds: [1, 2]\nmetrics: [ate, rmse_xy, cpu_per_update]\n"
    "objectives: [{metric: ate}, {metric: cpu_per_update}]\n";

struct StudyFixture {
  testing::TempDir dir;
  Study study;
  StudyFixture() {
    testing::WriteText(dir.File("project.yaml"), ProjectYaml());
    testing::WriteText(dir.File("study.yaml"), kStudy);
    auto s = LoadStudy(dir.File("study.yaml"), *testing::Registry());
    EXPECT_TRUE(s.ok()) << s.status().ToString();
    if (s.ok()) study = *s;
  }
  Expected<StudySummary> Run(const std::string& out, int jobs = 1, int shard = 1, int shards = 1) {
    StudyRunOptions o;
    o.out_dir = dir.File(out);
    o.jobs = jobs;
    o.shard_index = shard, o.shard_count = shards;
    return RunStudy(study, testing::Registry(), o);
  }
  std::vector<StudyRow> Rows(const std::string& out) {
    auto rows = ReadStudyRows(dir.File(out));
    EXPECT_TRUE(rows.ok()) << rows.status().ToString();
    std::vector<StudyRow> r = rows.ok() ? *rows : std::vector<StudyRow>{};
    SortStudyRows(study, r);
    return r;
  }
};

TEST(StudyRunnerTest, EveryRunIsARowAndJobsShardsAndMergeAgree) {
  StudyFixture f;
  auto one = f.Run("one");
  ASSERT_TRUE(one.ok()) << one.status().ToString();
  EXPECT_EQ(one->runs, 8u);  // 4 points x 2 seeds
  EXPECT_EQ(one->ran, 8u);
  EXPECT_EQ(one->failed, 0u);
  const std::vector<StudyRow> rows = f.Rows("one");
  ASSERT_EQ(rows.size(), 8u);
  for (const StudyRow& r : rows) {
    EXPECT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.project, "project.yaml");
    EXPECT_TRUE(std::isfinite(r.Metric("ate"))) << r.point;
    EXPECT_TRUE(std::isfinite(r.Metric("rmse_xy"))) << r.point;
    EXPECT_GT(r.Metric("cpu_per_update"), 0.0);
    EXPECT_EQ(r.params.size(), 2u);
  }
  // Another seed is another simulation: the same point differs.
  EXPECT_NE(rows[0].Metric("ate"), rows[4].Metric("ate"));
  EXPECT_EQ(rows[0].seed, 1);
  EXPECT_EQ(rows[4].seed, 2);
  // results.csv: a header and a line per row.
  auto csv = ReadFileToString(f.dir.File("one/results.csv"));
  ASSERT_TRUE(csv.ok());
  EXPECT_EQ(std::count(csv->begin(), csv->end(), '\n'), 9);
  EXPECT_EQ(csv->rfind("point,project,pipeline,seed,amcl.laser_z_hit,amcl.alpha1,ate,", 0), 0u) << *csv;

  auto two = f.Run("jobs2", 2);
  ASSERT_TRUE(two.ok()) << two.status().ToString();
  std::string why;
  EXPECT_TRUE(SameResults(rows, f.Rows("jobs2"), &why)) << why;

  ASSERT_TRUE(f.Run("shard1", 1, 1, 2).ok());
  auto shard2 = f.Run("shard2", 1, 2, 2);
  ASSERT_TRUE(shard2.ok());
  EXPECT_EQ(shard2->runs, 4u);
  auto merged = MergeStudyShards(f.study, {f.dir.File("shard2"), f.dir.File("shard1")}, f.dir.File("merged"));
  ASSERT_TRUE(merged.ok()) << merged.status().ToString();
  EXPECT_EQ(merged->rows, 8u);
  EXPECT_EQ(merged->shards, 2u);
  auto merged_rows = ReadStudyRows(f.dir.File("merged"));
  ASSERT_TRUE(merged_rows.ok());
  EXPECT_TRUE(SameResults(rows, *merged_rows, &why)) << why;  // in study order already
  auto file = StudyFileOf(f.dir.File("shard1"));
  ASSERT_TRUE(file.ok());
  EXPECT_EQ(*file, f.study.file);
}

TEST(StudyRunnerTest, AResumedStudyRunsOnlyTheMissingRuns) {
  StudyFixture f;
  ASSERT_TRUE(f.Run("full").ok());
  const std::vector<StudyRow> full = f.Rows("full");
  ASSERT_EQ(full.size(), 8u);
  // What a kill after three runs leaves: three whole lines and a fourth cut short.
  ASSERT_TRUE(f.Run("killed").ok());
  auto text = ReadFileToString(f.dir.File("killed/rows.jsonl"));
  ASSERT_TRUE(text.ok());
  std::size_t cut = 0;
  for (int i = 0; i < 3; ++i) cut = text->find('\n', cut) + 1;
  testing::WriteText(f.dir.File("killed/rows.jsonl"), text->substr(0, cut + 40));
  auto resumed = f.Run("killed", 2);
  ASSERT_TRUE(resumed.ok()) << resumed.status().ToString();
  EXPECT_EQ(resumed->skipped, 3u);
  EXPECT_EQ(resumed->ran, 5u);
  // The cut row was dropped before the new ones were appended: the file
  // holds the study's eight rows, as the uninterrupted one does.
  std::string why;
  EXPECT_TRUE(SameResults(full, f.Rows("killed"), &why)) << why;
  // Started again on a finished folder: nothing to run.
  auto finished = f.Run("full");
  ASSERT_TRUE(finished.ok());
  EXPECT_EQ(finished->ran, 0u);
  EXPECT_EQ(finished->skipped, 8u);
}

TEST(StudyRunnerTest, AnotherStudysFolderIsRefusedAndShardsOfTwoStudiesAreNotMerged) {
  StudyFixture f;
  ASSERT_TRUE(f.Run("a", 1, 1, 4).ok());
  testing::WriteText(f.dir.File("study.yaml"), std::string(kStudy) + "# edited\n");
  auto edited = LoadStudy(f.dir.File("study.yaml"), *testing::Registry());
  ASSERT_TRUE(edited.ok());
  StudyRunOptions o;
  o.out_dir = f.dir.File("a");
  auto refused = RunStudy(*edited, testing::Registry(), o);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("another study file"), std::string::npos) << refused.status().message();
  o.out_dir = f.dir.File("b");
  o.shard_index = 2, o.shard_count = 4;
  ASSERT_TRUE(RunStudy(*edited, testing::Registry(), o).ok());
  auto merged = MergeStudyShards(*edited, {f.dir.File("a"), f.dir.File("b")}, f.dir.File("m"));
  ASSERT_FALSE(merged.ok());
  EXPECT_NE(merged.status().message().find("another study file"), std::string::npos) << merged.status().message();
}

}  // namespace
}  // namespace locstudio

namespace locstudio {
namespace {

// The bundled studies load as written, and the holdout study shows what
// the big one is for: its best set (point 86 of amcl-intel-corridor's
// report) carries over to a log the study never saw. On ACES over 10
// filter seeds: defaults 0.094 m, the study's set 0.079 m (ATE RMSE).
TEST(StudyRunnerTest, BundledStudiesLoadAndTheBestSetBeatsTheDefaultsOnAces) {
  LS_REQUIRE_DATA("carmen/intel-corrected.log.gz");
  LS_REQUIRE_DATA("carmen/aces-corrected.log.gz");
  ::setenv("LOCSTUDIO_DATA_DIR", testing::DataDir().string().c_str(), 1);  // where the projects read their logs
  const fs::path studies = fs::path(LOCSTUDIO_STUDY_TEST_SOURCE_DIR) / "projects/studies";
  auto big = LoadStudy((studies / "amcl-intel-corridor.yaml").string(), *testing::Registry());
  ASSERT_TRUE(big.ok()) << big.status().ToString();
  auto points = MakeStudyPoints(*big);
  ASSERT_TRUE(points.ok()) << points.status().ToString();
  EXPECT_EQ(points->size(), 200u);
  EXPECT_EQ(StudyRuns(*big, *points).size(), 1200u);  // x 2 projects x 3 seeds

  auto holdout = LoadStudy((studies / "amcl-aces-holdout.yaml").string(), *testing::Registry());
  ASSERT_TRUE(holdout.ok()) << holdout.status().ToString();
  testing::TempDir dir;
  StudyRunOptions o;
  o.out_dir = dir.File("out");
  o.jobs = 2;
  auto summary = RunStudy(*holdout, testing::Registry(), o);
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  EXPECT_EQ(summary->ran, 20u);
  EXPECT_EQ(summary->failed, 0u);
  auto rows = ReadStudyRows(o.out_dir);
  ASSERT_TRUE(rows.ok()) << rows.status().ToString();
  const std::vector<PointSummary> means = SummarizePoints(*holdout, *rows);
  ASSERT_EQ(means.size(), 2u);
  const double defaults = means[0].Mean("ate"), tuned = means[1].Mean("ate");
  EXPECT_LT(defaults, 0.11);
  EXPECT_LT(tuned, 0.9 * defaults) << "defaults " << defaults << " m, the study's set " << tuned << " m";
  EXPECT_EQ(means[1].Mean("lost_s"), 0.0);
}

}  // namespace
}  // namespace locstudio
