// ParameterPanel: rows come from the pipelines' field tables; an out-of-range
// value shows an inline message and is not applied; only non-default values
// become assignments; named sets load back and compare.

#include <gtest/gtest.h>

#include <QComboBox>
#include <QLabel>
#include <QSignalSpy>

#include "engine/project/pipeline_run.h"
#include "tests/testing/registry.h"
#include "widgets/studio/parameter_panel.h"

namespace locstudio {
namespace {

// A panel for a project that names no pipelines of its own: every registry pipeline.
class DefaultPanel : public ParameterPanel {
 public:
  DefaultPanel() { setPipelines(testing::Registry(), DefaultPipelines(*testing::Registry())); }
};

TEST(ParameterPanel, ListsEveryRegisteredPipeline) {
  DefaultPanel panel;
  EXPECT_EQ(panel.pipelines(), (std::vector<std::string>{"mcl", "amcl", "emcl2", "lidar_odom"}));  // registry order
  EXPECT_FALSE(panel.value("amcl", "amcl.max_particles").isEmpty());
  ParameterPanel empty;
  EXPECT_TRUE(empty.pipelines().empty()) << "no project, no pipelines";
}

TEST(ParameterPanel, OutOfRangeValueShowsAMessageAndIsNotApplied) {
  DefaultPanel panel;
  const QString before = panel.value("amcl", "amcl.max_particles");
  QSignalSpy changed(&panel, &ParameterPanel::parametersChanged);
  const QString message = panel.setValue("amcl", "amcl.max_particles", "-5");
  EXPECT_TRUE(message.contains("max_particles")) << message.toStdString();
  EXPECT_TRUE(message.contains("not applied")) << message.toStdString();
  EXPECT_EQ(panel.value("amcl", "amcl.max_particles"), before);
  EXPECT_EQ(changed.count(), 0);
  EXPECT_TRUE(panel.assignments("amcl").empty());
  EXPECT_FALSE(panel.setValue("amcl", "amcl.max_particles", "abc").isEmpty());
  const QString message_ok = panel.setValue("amcl", "amcl.max_particles", "1500");
  EXPECT_TRUE(message_ok.isEmpty()) << message_ok.toStdString();
  EXPECT_EQ(changed.count(), 1);
  EXPECT_EQ(panel.assignments("amcl"), (std::vector<std::string>{"amcl.max_particles=1500"}));
  EXPECT_EQ(panel.currentSetLabel(), "project*");
}

TEST(ParameterPanel, ABrokenRuleBetweenFieldsIsFlaggedOnBothFields) {
  DefaultPanel panel;
  QSignalSpy changed(&panel, &ParameterPanel::parametersChanged);
  // In range on its own (min 1), but below amcl.min_particles (500).
  const QString message = panel.setValue("amcl", "amcl.max_particles", "300");
  EXPECT_TRUE(message.contains("min_particles: must not exceed max_particles")) << message.toStdString();
  EXPECT_EQ(panel.value("amcl", "amcl.max_particles"), "300");  // applied: the user fixes the other field next
  EXPECT_EQ(changed.count(), 1);  // the re-run goes ahead and fails as a row (studio_window_test)
  // Both fields are red with the message.
  int flagged = 0;
  for (QLabel* label : panel.findChildren<QLabel*>()) {
    if (!label->isHidden() && label->text().contains("must not exceed")) ++flagged;
  }
  EXPECT_EQ(flagged, 2);
  // Fixing the other field clears both and starts the run.
  EXPECT_TRUE(panel.setValue("amcl", "amcl.min_particles", "100").isEmpty());
  EXPECT_EQ(changed.count(), 2);
  flagged = 0;
  for (QLabel* label : panel.findChildren<QLabel*>()) {
    if (!label->isHidden() && label->text().contains("must not exceed")) ++flagged;
  }
  EXPECT_EQ(flagged, 0);
  EXPECT_EQ(panel.assignments("amcl"), (std::vector<std::string>{"amcl.min_particles=100", "amcl.max_particles=300"}));
}

TEST(ParameterPanel, SavedSetsLoadBackAndCompare) {
  DefaultPanel panel;
  ASSERT_TRUE(panel.setValue("amcl", "amcl.max_particles", "1500").isEmpty());
  panel.saveSet("fewer");
  EXPECT_EQ(panel.currentSetLabel(), "fewer");
  ASSERT_TRUE(panel.loadSet("default"));
  EXPECT_TRUE(panel.assignments("amcl").empty());
  EXPECT_EQ(panel.compareSets("default", "fewer"), "amcl:\n  amcl.max_particles: 2000 | 1500");
  ASSERT_TRUE(panel.loadSet("fewer"));
  EXPECT_EQ(panel.value("amcl", "amcl.max_particles"), "1500");
  EXPECT_FALSE(panel.loadSet("no such set"));
}

TEST(ParameterPanel, EnumFieldsAreComboBoxesAndNestedFieldsHaveRows) {
  DefaultPanel panel;
  // laser_model_type is an enum field: a combo box of the names users
  // write, and picking one applies it (mcl's row comes first).
  QComboBox* laser = nullptr;
  for (QComboBox* c : panel.findChildren<QComboBox*>()) {
    QStringList items;
    for (int i = 0; i < c->count(); ++i) items << c->itemText(i);
    if (items == QStringList{"likelihood_field", "likelihood_field_prob", "beam"}) {
      laser = c;
      break;
    }
  }
  ASSERT_NE(laser, nullptr);
  EXPECT_EQ(laser->currentText(), "likelihood_field_prob");  // the default (nav2: likelihood_field)
  emit laser->activated(2);
  EXPECT_EQ(panel.value("mcl", "mcl.laser_model_type"), "beam");
  EXPECT_EQ(panel.assignments("mcl"), (std::vector<std::string>{"mcl.laser_model_type=beam"}));
  EXPECT_FALSE(panel.setValue("amcl", "amcl.laser_model_type", "sonar").isEmpty());
  // The LiDAR odometry a filter embeds has rows of its own, under the
  // filter's section.
  ASSERT_TRUE(panel.setValue("amcl", "amcl.lidar_odom.search.linear_window", "0.3").isEmpty());
  ASSERT_TRUE(panel.setValue("amcl", "amcl.motion_source", "lidar_odom").isEmpty());
  EXPECT_EQ(panel.assignments("amcl"),
            (std::vector<std::string>{"amcl.motion_source=lidar_odom", "amcl.lidar_odom.search.linear_window=0.3"}));
  EXPECT_EQ(panel.value("lidar_odom", "lidar_odom.search.linear_window"), "0.2");  // the pipeline's own, apart
}

TEST(ParameterPanel, SearchHidesRowsThatDoNotMatch) {
  DefaultPanel panel;
  panel.show();
  panel.setFilter("max_particles");
  int visible = 0;
  for (QLabel* l : panel.findChildren<QLabel*>()) {
    if (l->isVisible() && l->text().endsWith("max_particles")) ++visible;
    if (l->isVisible()) {
      EXPECT_FALSE(l->text().endsWith("pf_err")) << "pf_err does not match the search";
    }
  }
  EXPECT_GE(visible, 1);
}

}  // namespace
}  // namespace locstudio
