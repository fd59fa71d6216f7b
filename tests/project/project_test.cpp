// project.yaml: strict reading, errors naming file:line, saving, presets.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "engine/core/file_util.h"
#include "engine/pipeline/default_registry.h"
#include "engine/project/pipeline_run.h"
#include "engine/project/project.h"
#include "tests/testing/mutations.h"
#include "tests/testing/registry.h"
#include "tests/testing/test_data.h"
#include "tests/testing/yaml_values.h"

namespace locstudio {
namespace {

namespace fs = std::filesystem;

const char* kFull = R"(schema_version: 1
name: demo
input:
  simulate: worlds/scenario.yaml
  seed: 5
  set: [scenario.duration=8, lidar.beams=90]
map:
  build: ground_truth
mapping:
  resolution: 0.1
ground_truth_points:
  every: 2.5
evaluate:
  max_difference: 0.05
report:
  title: Demo report
  plot_width: 640
pipelines:
  - name: fast-amcl
    pipeline: amcl
    seed: 7
    init: [1.5, 1.2, 0.25]
    params:
      amcl:
        max_particles: 300
        min_particles: 100
  - {pipeline: lidar_odom, init: gt}
)";

Expected<Project> ParseAt(const std::string& text, const std::string& file = "/p/project.yaml") {
  return Project::Parse(text, file, *testing::Registry());
}

TEST(ProjectTest, ReadsEverySectionAndResolvesPathsAgainstTheFile) {
  auto p = ParseAt(kFull);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(p->name, "demo");
  EXPECT_EQ(p->input.simulate, "worlds/scenario.yaml");
  EXPECT_EQ(p->Resolve(p->input.simulate), "/p/worlds/scenario.yaml");
  EXPECT_EQ(p->Resolve("/abs/x.yaml"), "/abs/x.yaml");
  EXPECT_EQ(p->input.seed, 5);
  ASSERT_EQ(p->input.set.size(), 2u);
  EXPECT_EQ(p->input.set[1], "lidar.beams=90");
  EXPECT_EQ(p->map.build, "ground_truth");
  EXPECT_DOUBLE_EQ(p->mapping.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(p->gt_points.every_s, 2.5);
  EXPECT_DOUBLE_EQ(p->evaluation.max_difference_s, 0.05);
  EXPECT_EQ(p->evaluation.align, "none");  // the project default, not the evaluator's se3
  EXPECT_EQ(p->report.title, "Demo report");
  EXPECT_EQ(p->report.plot_width_px, 640);
  ASSERT_EQ(p->pipelines.size(), 2u);
  const PipelineSpec& a = p->pipelines[0];
  EXPECT_EQ(a.name, "fast-amcl");
  EXPECT_EQ(a.pipeline, "amcl");
  EXPECT_EQ(a.seed, 7u);
  EXPECT_EQ(a.init, "1.5,1.2,0.25");
  ASSERT_EQ(a.params.size(), 2u);
  EXPECT_EQ(a.params[0].section, "amcl");
  EXPECT_EQ(a.params[0].key, "max_particles");
  EXPECT_EQ(a.params[0].value, "300");
  EXPECT_EQ(a.params[0].line, 25);
  EXPECT_EQ(p->pipelines[1].name, "lidar_odom");  // the pipeline names an unnamed entry
  EXPECT_EQ(p->FindPipeline("lidar_odom"), 1);
  EXPECT_EQ(p->FindPipeline("nope"), -1);
}

// A data folder that differs per machine: ${NAME} and ${NAME:-default}
// expand when the path is used, and the project file keeps them as written.
TEST(ProjectTest, PathsExpandEnvironmentVariablesWithDefaults) {
  ::unsetenv("LOCSTUDIO_TEST_DATA");
  EXPECT_EQ(ExpandEnvPath("plain/path.log"), "plain/path.log");
  EXPECT_EQ(ExpandEnvPath("${LOCSTUDIO_TEST_DATA:-../data}/intel.log"), "../data/intel.log");
  std::string unset;
  EXPECT_EQ(ExpandEnvPath("${LOCSTUDIO_TEST_DATA}/intel.log", &unset), "${LOCSTUDIO_TEST_DATA}/intel.log");
  EXPECT_EQ(unset, "LOCSTUDIO_TEST_DATA");
  EXPECT_EQ(ExpandEnvPath("${unclosed/x"), "${unclosed/x");

  const std::string text =
      "schema_version: 1\nname: env\ninput:\n  log: ${LOCSTUDIO_TEST_DATA:-../data}/intel.log\n"
      "map: {build: ground_truth}\npipelines:\n  - {pipeline: amcl}\n";
  auto p = ParseAt(text);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  EXPECT_EQ(p->Resolve(p->input.log), "/data/intel.log");  // the default, relative to /p
  ::setenv("LOCSTUDIO_TEST_DATA", "/mnt/logs", 1);
  EXPECT_EQ(p->Resolve(p->input.log), "/mnt/logs/intel.log");
  ::setenv("LOCSTUDIO_TEST_DATA", "rel/logs", 1);  // relative to where it was set, not to the project
  EXPECT_EQ(p->Resolve(p->input.log), (fs::current_path() / "rel/logs/intel.log").string());

  testing::TempDir dir;
  fs::create_directories(dir.File("moved"));
  ASSERT_TRUE(p->Save(dir.File("moved/project.yaml")).ok());
  auto again = Project::Load(dir.File("moved/project.yaml"), *testing::Registry());
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(again->input.log,
            "${LOCSTUDIO_TEST_DATA:-../data}/intel.log");  // not rebased: it names a place per machine
  ::unsetenv("LOCSTUDIO_TEST_DATA");

  auto missing = ParseAt(
      "schema_version: 1\nname: env\ninput:\n  log: ${LOCSTUDIO_TEST_DATA}/intel.log\n"
      "map: {build: ground_truth}\npipelines:\n  - {pipeline: amcl}\n");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("/p/project.yaml:4"), std::string::npos) << missing.status().message();
  EXPECT_NE(missing.status().message().find("${LOCSTUDIO_TEST_DATA} is not set"), std::string::npos)
      << missing.status().message();
}

void ExpectError(const std::string& text, const std::string& where, const std::string& what) {
  auto p = ParseAt(text);
  ASSERT_FALSE(p.ok()) << "accepted:\n" << text;
  EXPECT_NE(p.status().message().find(where), std::string::npos) << p.status().message();
  EXPECT_NE(p.status().message().find(what), std::string::npos) << p.status().message();
}

TEST(ProjectTest, UnknownKeysAreErrorsNamingFileAndLine) {
  ExpectError("name: x\ninput: {log: a.log}\ncolour: red\n", "/p/project.yaml:3", "unknown key 'colour'");
  ExpectError("name: x\ninput:\n  log: a.log\n  sped: 3\n", "/p/project.yaml:4", "input.sped");
  ExpectError("name: x\ninput: {log: a.log}\npipelines:\n  - {pipeline: lidar_odom, colour: 1}\n", "/p/project.yaml:4",
              "colour");
}

TEST(ProjectTest, ParametersAreCheckedAgainstThePipelinesFieldTables) {
  const std::string head =
      "name: x\ninput: {log: a.log}\nmap: {file: m.yaml}\npipelines:\n  - pipeline: amcl\n"
      "    params:\n      amcl:\n";
  ExpectError(head + "        max_particles: 300\n        no_such_key: 1\n", "/p/project.yaml:9", "no_such_key");
  ExpectError(head + "        max_particles: -5\n", "/p/project.yaml:8", "max_particles");
  ExpectError(
      "name: x\ninput: {log: a.log}\nmap: {file: m.yaml}\npipelines:\n  - pipeline: amcl\n"
      "    params:\n      emcl2: {num_particles: 10}\n",
      "/p/project.yaml:7", "emcl2");
}

TEST(ProjectTest, NestedPipelineParametersReadAsDottedKeysAndSaveBack) {
  const std::string text =
      "name: x\ninput: {log: a.log}\nmap: {file: m.yaml}\npipelines:\n  - pipeline: amcl\n"
      "    params:\n      amcl:\n        motion_source: lidar_odom\n"
      "        lidar_odom:\n          search: {linear_window: 0.3}\n"
      "          refine.prior_rotation_sigma: 0.1\n";
  auto p = ParseAt(text);
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  const std::vector<ParamSetting>& params = p->pipelines[0].params;
  ASSERT_EQ(params.size(), 3u);
  EXPECT_EQ(params[1].key, "lidar_odom.search.linear_window");
  EXPECT_EQ(params[1].value, "0.3");
  EXPECT_EQ(params[1].line, 10);
  EXPECT_EQ(params[2].key, "lidar_odom.refine.prior_rotation_sigma");
  auto q = ParseAt(p->ToYaml());
  ASSERT_TRUE(q.ok()) << q.status().ToString() << "\n" << p->ToYaml();
  ASSERT_EQ(q->pipelines[0].params.size(), 3u);
  EXPECT_EQ(q->pipelines[0].params[1].key, "lidar_odom.search.linear_window");
  // Checked against the nested tables, with the line.
  ExpectError(
      "name: x\ninput: {log: a.log}\nmap: {file: m.yaml}\npipelines:\n  - pipeline: amcl\n"
      "    params:\n      amcl:\n        lidar_odom:\n          search: {linear_windw: 0.3}\n",
      "/p/project.yaml:9", "amcl.lidar_odom.search.linear_windw");
  ExpectError(text + "          search.linear_window: 0.4\n", "/p/project.yaml:12", "duplicate key");
}

TEST(ProjectTest, InputMapAndPipelinesAreChecked) {
  ExpectError("name: x\n", "/p/project.yaml", "missing 'input'");
  ExpectError("name: x\ninput: {log: a.log, simulate: s.yaml}\n", "/p/project.yaml", "exactly one");
  ExpectError("name: x\ninput: {log: a.log}\nmap: {build: magic}\n", "/p/project.yaml:3",
              "ground_truth, slam or world");
  ExpectError("name: x\ninput: {log: a.log}\npipelines: [{pipeline: vo2}]\n", "/p/project.yaml:3",
              "unknown pipeline 'vo2'");
  ExpectError("name: x\ninput: {log: a.log}\npipelines: [{pipeline: amcl}]\n", "/p/project.yaml", "needs a map");
  ExpectError("name: x\ninput: {log: a.log}\npipelines: [{pipeline: lidar_odom}, {pipeline: lidar_odom}]\n",
              "/p/project.yaml", "duplicate name");
  ExpectError("name: x\ninput: {log: a.log}\npipelines: [{pipeline: lidar_odom, init: north}]\n", "/p/project.yaml:3",
              "x,y,yaw");
  ExpectError("schema_version: 2\nname: x\ninput: {log: a.log}\n", "/p/project.yaml:1", "schema_version");
  ExpectError("name: x\ninput: {log: a.log}\nmap: [\n", "/p/project.yaml", "invalid YAML");
}

TEST(ProjectTest, ToYamlReadsBackToTheSameProject) {
  auto p = ParseAt(kFull);
  ASSERT_TRUE(p.ok());
  const std::string yaml = p->ToYaml();
  auto q = ParseAt(yaml);
  ASSERT_TRUE(q.ok()) << q.status().ToString() << "\n" << yaml;
  EXPECT_EQ(q->ToYaml(), yaml);
  EXPECT_EQ(q->input.set, p->input.set);
  EXPECT_EQ(q->pipelines[0].init, "1.5,1.2,0.25");
  EXPECT_EQ(q->pipelines[0].params.size(), 2u);
  EXPECT_EQ(q->report.title, "Demo report");
}

TEST(ProjectTest, SaveElsewhereRebasesRelativePaths) {
  testing::TempDir dir;
  fs::create_directories(dir.path() / "a" / "b");
  auto p = ParseAt(kFull, dir.File("a/project.yaml"));
  ASSERT_TRUE(p.ok());
  const std::string moved = dir.File("a/b/project.yaml");
  ASSERT_TRUE(p->Save(moved).ok());
  auto q = Project::Load(moved, *testing::Registry());
  ASSERT_TRUE(q.ok()) << q.status().ToString();
  EXPECT_EQ(q->input.simulate, "../worlds/scenario.yaml");
  EXPECT_EQ(fs::path(q->Resolve(q->input.simulate)), fs::path(p->Resolve(p->input.simulate)));
}

TEST(ProjectTest, PipelineSpecSetReplacesOrAddsAParameter) {
  PipelineSpec spec;
  spec.Set("amcl", "max_particles", "300");
  spec.Set("amcl", "max_particles", "400");
  spec.Set("amcl", "min_particles", "50");
  ASSERT_EQ(spec.params.size(), 2u);
  EXPECT_EQ(spec.params[0].value, "400");
  EXPECT_EQ(spec.params[1].key, "min_particles");
}

TEST(ProjectTest, InitialPoseTexts) {
  Trajectory gt;
  gt.Add(SecondsToStamp(2.0), Pose2(1, 2, 0.5));
  auto a = ParseInitialPose("gt", gt);
  ASSERT_TRUE(a.ok());
  EXPECT_FALSE(a->global);
  EXPECT_DOUBLE_EQ(a->T_map_base.y(), 2.0);
  EXPECT_TRUE(ParseInitialPose("global", gt)->global);
  EXPECT_TRUE(ParseInitialPose("", Trajectory{})->global);
  EXPECT_DOUBLE_EQ(ParseInitialPose("3, 4, -1", gt)->T_map_base.yaw(), -1.0);
  EXPECT_FALSE(ParseInitialPose("gt", Trajectory{}).ok());
  EXPECT_FALSE(ParseInitialPose("1,2", gt).ok());
  EXPECT_EQ(InitialPoseText(InitialPose::At(Pose2(1, 2, 0.5))), "1.0000,2.0000,0.5000");
}

TEST(ProjectTest, AwkwardStringsRoundTripThroughToYaml) {
  Project p;
  p.input.simulate = "worlds/scenario.yaml";
  p.map.build = "ground_truth";
  int n = 0;
  for (const std::string& v : testing::AwkwardYamlStrings()) {
    p.input.set.push_back(v);
    if (v.empty() || v.find('\\') != std::string::npos) continue;  // pipeline names: not empty, no path separator
    PipelineSpec spec;
    spec.name = v;
    spec.pipeline = "lidar_odom";
    spec.seed = static_cast<std::uint64_t>(++n);
    p.pipelines.push_back(spec);
  }
  for (const std::string& v : testing::AwkwardYamlStrings()) {
    if (v.empty()) continue;
    p.name = v;
    p.report.title = v;
    p.input.simulate = v + ".yaml";
    const std::string yaml = p.ToYaml();
    auto q = ParseAt(yaml);
    ASSERT_TRUE(q.ok()) << "'" << v << "': " << q.status().ToString() << "\n" << yaml;
    EXPECT_EQ(q->name, v) << yaml;
    EXPECT_EQ(q->report.title, v) << yaml;
    EXPECT_EQ(q->input.simulate, v + ".yaml") << yaml;
    EXPECT_EQ(q->input.set, p.input.set) << yaml;
    ASSERT_EQ(q->pipelines.size(), p.pipelines.size()) << yaml;
    for (std::size_t i = 0; i < p.pipelines.size(); ++i) EXPECT_EQ(q->pipelines[i].name, p.pipelines[i].name);
  }
}

TEST(ProjectTest, CrossSectionFailuresNameTheLineOfTheEntryAtFault) {
  const std::string head = "name: x\ninput: {log: a.log}\npipelines:\n";
  ExpectError(head + "  - {pipeline: lidar_odom}\n  - name: b\n    pipeline: lidar_odom\n  - {pipeline: lidar_odom}\n",
              "/p/project.yaml:7: ", "duplicate name 'lidar_odom'");
  ExpectError(head + "  - {pipeline: lidar_odom}\n  - name: b\n    pipeline: vo2\n",
              "/p/project.yaml:5: ", "unknown pipeline 'vo2'");
  ExpectError(head + "  - {pipeline: lidar_odom}\n  - {pipeline: amcl}\n", "/p/project.yaml:5: ", "needs a map");
  ExpectError(head + "  - {pipeline: lidar_odom, name: a/b}\n", "/p/project.yaml:4: ", "may not contain '/'");
  ExpectError("name: x\ninput:\nmap: {file: m.yaml}\n", "/p/project.yaml:2: ", "exactly one");
  ExpectError("input: {log: a.log}\nname: ''\n", "/p/project.yaml:2: ", "name: must not be empty");
  // Made in code, the same checks have no line to name.
  Project p;
  p.input.log = "a.log";
  p.pipelines.resize(2);
  p.pipelines[0].name = p.pipelines[1].name = "a";
  p.pipelines[0].pipeline = p.pipelines[1].pipeline = "lidar_odom";
  EXPECT_EQ(p.Validate(*testing::Registry()).message(), "pipelines: duplicate name 'a'");
  EXPECT_EQ(p.Validate(*testing::Registry(), "/q/project.yaml").message(),
            "/q/project.yaml: pipelines: duplicate name 'a'");
}

// An accepted project passes its own checks, and every number in it (the
// sections, each pipeline's parameters and initial pose) is finite and in range.
void ExpectFiniteAndValid(Project& p, const std::string& what) {
  EXPECT_TRUE(p.Validate(*testing::Registry()).ok()) << what << ": " << p.Validate(*testing::Registry()).message();
  for (const ConfigView& v : {Bind("mapping", p.mapping), Bind("ground_truth_points", p.gt_points),
                              Bind("evaluate", p.evaluation), Bind("report", p.report), Bind("input", p.input)}) {
    EXPECT_TRUE(v.CheckRanges().ok()) << what << ": " << v.CheckRanges().message();
  }
  const LocalizerRegistry registry = MakeDefaultRegistry();
  for (const PipelineSpec& spec : p.pipelines) {
    auto factory = MakeConfiguredFactory(registry, spec);
    ASSERT_TRUE(factory.ok()) << what << ": " << factory.status().message();
    for (const ConfigView& v : (*factory)->Parameters()) EXPECT_TRUE(v.CheckRanges().ok()) << what;
    if (spec.init == "gt" || spec.init == "global") continue;
    auto init = ParseInitialPose(spec.init, Trajectory{});
    ASSERT_TRUE(init.ok()) << what;
    EXPECT_TRUE(std::isfinite(init->T_map_base.x()) && std::isfinite(init->T_map_base.y()) &&
                std::isfinite(init->T_map_base.yaw()))
        << what << ": " << spec.init;
  }
}

TEST(ProjectTest, MutatedFilesGiveAProjectOrAnErrorNamingTheFile) {
  int variants = 0, errors = 0;
  for (std::uint64_t seed = 17; seed <= 19; ++seed) {
    for (const auto& m : testing::Mutate(kFull, seed)) {
      auto p = ParseAt(m.text);
      ++variants;
      if (p.ok()) {
        ExpectFiniteAndValid(*p, m.name);
        continue;
      }
      ++errors;
      EXPECT_EQ(p.status().message().rfind("/p/project.yaml", 0), 0u) << m.name << ": " << p.status().message();
    }
  }
  EXPECT_GT(errors, variants / 4);  // the mutations do reach the checks
  EXPECT_LT(errors, variants);      // and harmless ones are accepted
}

TEST(ProjectTest, EveryPresetProjectLoads) {
  const fs::path projects = fs::path(LOCSTUDIO_PROJECT_TEST_SOURCE_DIR) / "projects";
  int count = 0, kidnap_projects = 0;
  for (const auto& entry : fs::directory_iterator(projects)) {
    const fs::path file = entry.path() / "project.yaml";
    if (!fs::exists(file)) continue;
    auto p = Project::Load(file.string(), *testing::Registry());
    ASSERT_TRUE(p.ok()) << p.status().ToString();
    EXPECT_TRUE(fs::exists(p->Resolve(p->input.simulate))) << file;
    std::vector<std::string> names;
    for (const auto& spec : p->pipelines) names.push_back(spec.pipeline + (spec.init == "global" ? "@global" : ""));
    const std::string preset = entry.path().filename().string();
    if (preset.find("kidnap") != std::string::npos) {
      // The relocalization paper's kidnap benchmark (Sec. 7.3, Fig. 16): ours,
      // fusion AMCL and original AMCL (and EMCL2), and both from an unknown start.
      EXPECT_EQ(p->map.keyframes, "tour") << file;
      EXPECT_EQ(names, (std::vector<std::string>{"mcl_reloc", "fusion_amcl", "amcl", "emcl2", "mcl_reloc@global",
                                                 "amcl@global"}))
          << file;
      ++kidnap_projects;
      ++count;
      continue;
    }
    for (const char* lidar : {"mcl", "amcl", "emcl2", "lidar_odom"}) {
      EXPECT_NE(std::find(names.begin(), names.end(), lidar), names.end()) << file << ": " << lidar;
    }
    // The RGB-TOF paper's cases compare the visual pipelines with them; the
    // VACF paper's corridors compare VO with them.
    const bool visual = preset == "fast-textureless" || preset == "static-corridor";
    for (const char* camera : {"vo_opencv_rgbd", "vio_ekf"}) {
      EXPECT_EQ(std::find(names.begin(), names.end(), camera) != names.end(), visual) << file << ": " << camera;
    }
    const bool corridor = preset == "static-corridor" || preset == "dynamic-corridor";
    const bool vo = visual || corridor;
    EXPECT_EQ(std::find(names.begin(), names.end(), "vo") != names.end(), vo) << file;
    // The VACF paper's comparison: its filter beside MCL/EMCL2, LiDAR odometry and VO.
    EXPECT_EQ(std::find(names.begin(), names.end(), "vacf") != names.end(), corridor) << file;
    EXPECT_EQ(p->pipelines.size(), (visual ? 7u : vo ? 5u : 4u) + (corridor ? 1u : 0u)) << file;
    ++count;
  }
  EXPECT_EQ(count, 12);
  EXPECT_EQ(kidnap_projects, 8);  // the office and three corridors, each also with the camera covered
}

}  // namespace
}  // namespace locstudio
