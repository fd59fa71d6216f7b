#pragma once
// ParameterPanel: the pipelines of the open project, each a block with its
// seed and one row per field of its pipeline's ConfigViews (engine/core
// config field tables): name, editor, unit, range and default (the
// description is the tooltip), a reset-to-default button and an inline
// message when a typed value is out of range or not a number (such a value
// is not applied). A search box filters the rows; a tick box per pipeline
// (named as in project.yaml) selects which pipelines re-run; the seed box
// sets every pipeline's seed. Parameter sets (values + seeds) can be saved
// under a name, loaded and compared; "default" (every pipeline's defaults,
// seed 1) and "project" (the project's own values and seeds) are built in,
// the others are the user's and persist with the project (exportSets /
// importSets, engine/project/parameter_sets.h).

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <QStringList>
#include <QWidget>

#include "engine/project/parameter_sets.h"
#include "widgets/studio/run_compare.h"

class QLineEdit;
class QComboBox;
class QGridLayout;
class QHBoxLayout;
class QScrollArea;
class QSpinBox;

namespace locstudio {

class LocalizerRegistry;
struct PipelineSpec;

class ParameterPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ParameterPanel(QWidget* parent = nullptr);
  ~ParameterPanel() override;

  // Rebuilds the panel for a project's pipelines: each spec's values over
  // its pipeline's defaults, its seed, all ticked; stores that as the
  // "project" set, made current. Returns the problems (empty when every
  // value applied).
  QString setPipelines(std::shared_ptr<const LocalizerRegistry> registry, const std::vector<PipelineSpec>& specs);

  // The pipelines' names, in the project's order.
  std::vector<std::string> pipelines() const;
  std::vector<std::string> selectedPipelines() const;
  void setSelectedPipelines(const std::vector<std::string>& names);
  // The spec to run pipeline `name` with: the project's (pipeline type,
  // initial pose) with the panel's values (as settings over the defaults)
  // and seed.
  PipelineSpec spec(const std::string& name) const;
  // "section.key=value" for every field of `name` that differs from its default.
  std::vector<std::string> assignments(const std::string& name) const;
  // Applies `text` to pipeline `name`'s section.key as if typed; returns the
  // inline message shown (empty when the value was applied).
  QString setValue(const std::string& name, const std::string& section_key, const std::string& text);
  QString value(const std::string& name, const std::string& section_key) const;
  void resetAll();  // every value at its default (the seeds stay)
  // The seed box: the pipelines' common seed (the first one's when they differ).
  std::uint64_t seed() const;
  void setSeed(std::uint64_t seed);  // every pipeline's
  std::uint64_t seedOf(const std::string& name) const;
  void setSeedOf(const std::string& name, std::uint64_t seed);
  QSpinBox* seedBox() const { return seed_; }
  QComboBox* setsBox() const { return sets_box_; }

  // The user's sets (not "default" / "project"), for param_sets.yaml.
  std::vector<ParameterSet> exportSets() const;
  // Replaces the user's sets (the current values stay).
  void importSets(const std::vector<ParameterSet>& sets);

  QString currentSetName() const { return current_set_; }
  // The current set's name, with '*' when values or seeds differ from it.
  QString currentSetLabel() const;
  // Saves the current values (and seeds) as `name`; emits setsChanged for a
  // user set. The built-in names cannot be overwritten (returns false).
  bool saveSet(const QString& name);
  bool loadSet(const QString& name);
  // Whether the values or seeds differ from the current set's (its label
  // has '*'): unsaved parameter edits.
  bool isModified() const { return currentSetLabel().endsWith('*'); }
  // The current values and seeds become the "project" set, made current
  // (Save wrote them into the project file).
  void markProjectSaved() { storeSet("project"); }
  QStringList setNames() const;
  // The sets' values side by side (the Compare… dialog): per pipeline its
  // seed and every section.key, as the set has it over the defaults.
  ParameterTable compareTable(const QStringList& names) const;
  // The differing values, per pipeline: "amcl:\n  amcl.laser_z_hit: 0.9 | 0.8"
  // (and "  seed: 1 | 7").
  QString compareSets(const QString& a, const QString& b) const;
  void setFilter(const QString& text);

 signals:
  void parametersChanged();
  void setsChanged();  // a user set was saved: persist exportSets()

 private:
  struct Pipeline;
  struct Row;
  void buildBlocks();
  void addRows(Pipeline& p, int* r);
  void applyRow(Row& row, const QString& text);
  // Runs the pipeline's cross-field checks; on a failure flags the field the
  // message names and `edited`. True when the values are consistent.
  bool checkPipeline(Pipeline& p, Row* edited);
  void showRowValue(Row& row);
  void showCommonSeed();
  ParameterSet currentValues(const QString& name) const;
  void storeSet(const QString& name);
  Pipeline* find(const std::string& name) const;
  static bool isBuiltIn(const QString& name) { return name == "default" || name == "project"; }
  std::shared_ptr<const LocalizerRegistry> registry_;
  std::vector<std::unique_ptr<Pipeline>> pipelines_;
  std::vector<std::unique_ptr<Row>> rows_;
  std::map<QString, ParameterSet> sets_;
  QString current_set_ = "default";
  QLineEdit* search_;
  QComboBox* sets_box_;
  QSpinBox* seed_;
  QWidget* ticks_;
  QHBoxLayout* ticks_layout_;
  QScrollArea* scroll_;
  QGridLayout* grid_ = nullptr;
};

}  // namespace locstudio
