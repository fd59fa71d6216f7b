// Save's keys of a project file edited in place (project_edit.h): on the
// bundled dynamic-corridor project, the edited file differs from the
// original only in the lines of the keys that changed, and reads back
// (Project::Parse) with the new values.

#include <gtest/gtest.h>

#include <sstream>

#include "engine/core/file_util.h"
#include "engine/project/project_edit.h"
#include "tests/testing/registry.h"

namespace locstudio {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The lines of `a` that `b` does not have, and the other way round.
std::pair<std::vector<std::string>, std::vector<std::string>> Diff(const std::string& a, const std::string& b) {
  const auto la = Lines(a), lb = Lines(b);
  std::pair<std::vector<std::string>, std::vector<std::string>> out;
  for (const auto& l : la)
    if (std::find(lb.begin(), lb.end(), l) == lb.end()) out.first.push_back(l);
  for (const auto& l : lb)
    if (std::find(la.begin(), la.end(), l) == la.end()) out.second.push_back(l);
  return out;
}

class ProjectEdit : public ::testing::Test {
 protected:
  void SetUp() override {
    file_ = std::string(LOCSTUDIO_PROJECT_TEST_SOURCE_DIR) + "/projects/dynamic-corridor/project.yaml";
    text_ = *ReadFileToString(file_);
    auto p = Project::Parse(text_, file_, *testing::Registry());
    ASSERT_TRUE(p.ok()) << p.status().ToString();
    project_ = *p;
  }
  std::string file_, text_;
  Project project_;
};

TEST_F(ProjectEdit, AnUnchangedProjectIsNoChangeAndTheSameText) {
  auto changes = ProjectFileChanges(text_, file_, project_);
  ASSERT_TRUE(changes.ok()) << changes.status().ToString();
  EXPECT_TRUE(changes->empty());
  EXPECT_EQ(*EditProjectText(text_, file_, project_), text_);
}

TEST_F(ProjectEdit, OnlyTheChangedKeysLinesDifferAndTheFileReadsBackWithThem) {
  Project to = project_;
  to.map.build.clear();
  to.map.file = "map_edited.yaml";
  to.map.file_sha256 = std::string(64, 'a');
  to.gt_points.every_s = 0;
  to.gt_points.file = "gt_points.csv";
  to.pipelines[1].Set("amcl", "max_particles", "1500");
  to.pipelines[2].params.clear();  // emcl2 back at its defaults
  auto changes = ProjectFileChanges(text_, file_, to);
  ASSERT_TRUE(changes.ok()) << changes.status().ToString();
  std::vector<std::string> described;
  for (const auto& c : *changes) described.push_back(DescribeChange(c));
  EXPECT_EQ(described, (std::vector<std::string>{
                           "map.file: map.yaml -> map_edited.yaml",
                           "map.file_sha256: " + std::string(64, 'a') + " (added)",
                           "ground_truth_points.file: gt_points.csv (added)",
                           "ground_truth_points.every: 10 (removed)",
                           "pipelines[1].params.amcl.max_particles (amcl): 1500 (added)",
                           "pipelines[2].params.emcl2.num_particles (emcl2): 500 (removed)",
                       }));
  auto edited = EditProjectText(text_, file_, to);
  ASSERT_TRUE(edited.ok()) << edited.status().ToString();
  const auto [gone, added] = Diff(text_, *edited);
  EXPECT_EQ(gone, (std::vector<std::string>{
                      "  file: map.yaml          # the building as it was mapped: before the doors and carts changed",
                      "  every: 10",
                      "  - {name: amcl, pipeline: amcl, seed: 1, init: gt}",
                      "  - {name: emcl2, pipeline: emcl2, seed: 1, init: gt, params: {emcl2: {num_particles: 500}}}",
                  }))
      << *edited;
  EXPECT_EQ(added, (std::vector<std::string>{
                       "  file: map_edited.yaml   # the building as it was mapped: before the doors and carts changed",
                       "  file_sha256: " + std::string(64, 'a'),
                       "  file: gt_points.csv",
                       "  - {name: amcl, pipeline: amcl, seed: 1, init: gt, params: {amcl: {max_particles: 1500}}}",
                       "  - {name: emcl2, pipeline: emcl2, seed: 1, init: gt, params: {}}",
                   }))
      << *edited;
  EXPECT_EQ(edited->substr(0, text_.find("schema_version")), text_.substr(0, text_.find("schema_version")))
      << "the comments at the top";
  auto back = Project::Parse(*edited, file_, *testing::Registry());
  ASSERT_TRUE(back.ok()) << back.status().ToString() << "\n" << *edited;
  EXPECT_EQ(back->map.file, "map_edited.yaml");
  EXPECT_TRUE(back->map.build.empty());
  EXPECT_EQ(back->gt_points.file, "gt_points.csv");
  EXPECT_EQ(back->gt_points.every_s, 0.0);
  ASSERT_EQ(back->pipelines[1].params.size(), 1u);
  EXPECT_EQ(back->pipelines[1].params[0].value, "1500");
  EXPECT_TRUE(back->pipelines[2].params.empty());
  EXPECT_EQ(back->report.title, project_.report.title);
  EXPECT_EQ(back->input.set, project_.input.set);
}

TEST_F(ProjectEdit, AParameterKeepsItsPlaceAndSpellingInABlockFile) {
  const std::string text =
      "input: {log: run.log}\n"
      "map: {file: map.yaml}\n"
      "pipelines:\n"
      "  - name: amcl\n"
      "    pipeline: amcl\n"
      "    params:\n"
      "      amcl:   # tuned\n"
      "        max_particles: 2000   # two thousand\n"
      "        laser_z_hit: 0.90\n"
      "        lidar_odom:\n"
      "          search: {linear_window: 0.3}\n";
  auto p = Project::Parse(text, "p.yaml", *testing::Registry());
  ASSERT_TRUE(p.ok()) << p.status().ToString();
  Project to = *p;
  to.pipelines[0].Set("amcl", "max_particles", "900");
  to.pipelines[0].Set("amcl", "lidar_odom.search.linear_window", "0.5");
  auto edited = EditProjectText(text, "p.yaml", to);
  ASSERT_TRUE(edited.ok()) << edited.status().ToString();
  std::string expected = text;
  expected.replace(expected.find("2000   #"), 8, "900    #");
  expected.replace(expected.find("0.3}"), 3, "0.5");
  EXPECT_EQ(*edited, expected) << "the parameters in their places, the comments' columns kept";
}

TEST_F(ProjectEdit, AFileWithOtherPipelinesIsAnErrorNamingIt) {
  Project to = project_;
  to.pipelines.pop_back();
  auto edited = EditProjectText(text_, file_, to);
  ASSERT_FALSE(edited.ok());
  EXPECT_NE(edited.status().message().find("project.yaml"), std::string::npos) << edited.status().message();
}

}  // namespace
}  // namespace locstudio
