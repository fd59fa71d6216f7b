#pragma once
// ParameterPanel: generated from the pipelines' ConfigViews (engine/core
// config field tables): one row per field with its name, editor, unit,
// range and default (the description is the tooltip), a reset-to-default
// button and an inline message when a typed value is out of range or not a
// number (such a value is not applied). A search box filters the rows; a
// check box per pipeline selects which pipelines re-run; a spin box sets the
// runs' seed. Parameter sets (values + seed) can be saved under a name,
// loaded and compared; "default" (every pipeline's defaults) and "project"
// (the open project's pipeline parameters) are built in, the others are the
// user's and persist with the project (exportSets / importSets,
// parameter_sets.h).

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <QStringList>
#include <QWidget>

#include "widgets/studio/parameter_sets.h"

class QLineEdit;
class QComboBox;
class QGridLayout;
class QSpinBox;

namespace locstudio {

struct PipelineSpec;

class ParameterPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ParameterPanel(QWidget* parent = nullptr);
  ~ParameterPanel() override;

  std::vector<std::string> pipelines() const;
  std::vector<std::string> selectedPipelines() const;
  void setSelectedPipelines(const std::vector<std::string>& names);
  // "section.key=value" for every field that differs from its default.
  std::vector<std::string> assignments(const std::string& pipeline) const;
  // Applies `text` to pipeline's section.key as if typed; returns the inline
  // message shown (empty when the value was applied).
  QString setValue(const std::string& pipeline, const std::string& section_key, const std::string& text);
  QString value(const std::string& pipeline, const std::string& section_key) const;
  void resetAll();
  std::uint64_t seed() const;
  void setSeed(std::uint64_t seed);
  QSpinBox* seedBox() const { return seed_; }
  QComboBox* setsBox() const { return sets_box_; }

  // Starts from a project's pipelines: resets to the defaults, applies each
  // spec's params to its pipeline (the first spec of a pipeline type wins),
  // takes the first spec's seed and stores all that as the "project" set,
  // made current. Returns the problems (empty when every value applied).
  QString applyProject(const std::vector<PipelineSpec>& specs);
  // The user's sets (not "default" / "project"), for param_sets.yaml.
  std::vector<ParameterSet> exportSets() const;
  // Replaces the user's sets (the current values stay).
  void importSets(const std::vector<ParameterSet>& sets);

  QString currentSetName() const { return current_set_; }
  // The current set's name, with '*' when values differ from it.
  QString currentSetLabel() const;
  // Saves the current values (and seed) as `name`; emits setsChanged for a
  // user set. The built-in names cannot be overwritten (returns false).
  bool saveSet(const QString& name);
  bool loadSet(const QString& name);
  QStringList setNames() const;
  // One line per differing value: "amcl.laser.z_hit: 0.9 | 0.8" (and
  // "seed: 1 | 7").
  QString compareSets(const QString& a, const QString& b) const;
  void setFilter(const QString& text);

 signals:
  void parametersChanged();
  void setsChanged();  // a user set was saved: persist exportSets()

 private:
  struct Pipeline;
  struct Row;
  void buildRows();
  void applyRow(Row& row, const QString& text);
  void showRowValue(Row& row);
  void storeSet(const QString& name);
  static bool isBuiltIn(const QString& name) { return name == "default" || name == "project"; }
  std::vector<std::unique_ptr<Pipeline>> pipelines_;
  std::vector<std::unique_ptr<Row>> rows_;
  std::map<QString, ParameterSet> sets_;
  QString current_set_ = "default";
  QLineEdit* search_;
  QComboBox* sets_box_;
  QSpinBox* seed_;
  QGridLayout* grid_;
};

}  // namespace locstudio
