#pragma once
// NewProjectDialog: "new project from log + map" — a recorded log (CARMEN,
// TUM RGB-D folder, native dataset) and a map_server YAML.

#include <QDialog>

class QLineEdit;

namespace locstudio {

class NewProjectDialog : public QDialog {
  Q_OBJECT

 public:
  explicit NewProjectDialog(QWidget* parent = nullptr);
  QString logPath() const;
  QString mapPath() const;

 private:
  QLineEdit* log_;
  QLineEdit* map_;
};

}  // namespace locstudio
