#pragma once
// ParameterPanel: generated from the pipelines' ConfigViews (engine/core
// config field tables): one row per field with its name, editor, unit,
// range and default (the description is the tooltip), a reset-to-default
// button and an inline message when a typed value is out of range or not a
// number (such a value is not applied). A search box filters the rows; a
// check box per pipeline selects which pipelines re-run. Parameter sets can
// be saved under a name, loaded and compared.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <QStringList>
#include <QWidget>

class QLineEdit;
class QComboBox;
class QGridLayout;

namespace locstudio {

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

  QString currentSetName() const { return current_set_; }
  // The current set's name, with '*' when values differ from it.
  QString currentSetLabel() const;
  void saveSet(const QString& name);
  bool loadSet(const QString& name);
  QStringList setNames() const;
  // One line per differing value: "amcl.laser.z_hit: 0.9 | 0.8".
  QString compareSets(const QString& a, const QString& b) const;
  void setFilter(const QString& text);

 signals:
  void parametersChanged();

 private:
  struct Pipeline;
  struct Row;
  void buildRows();
  void applyRow(Row& row, const QString& text);
  void showRowValue(Row& row);
  std::vector<std::unique_ptr<Pipeline>> pipelines_;
  std::vector<std::unique_ptr<Row>> rows_;
  std::map<QString, std::map<std::string, std::vector<std::string>>> sets_;
  QString current_set_ = "default";
  QLineEdit* search_;
  QComboBox* sets_box_;
  QGridLayout* grid_;
};

}  // namespace locstudio
