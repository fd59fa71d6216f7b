#include "app/gui/new_project_dialog.h"

#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>

namespace locstudio {

namespace {

QWidget* PathRow(QLineEdit* edit, QWidget* parent, const QString& title, const QString& filter, bool allow_dir) {
  auto* row = new QWidget(parent);
  auto* h = new QHBoxLayout(row);
  h->setContentsMargins(0, 0, 0, 0);
  h->addWidget(edit, 1);
  auto* file = new QPushButton(QObject::tr("File…"), row);
  h->addWidget(file);
  QObject::connect(file, &QPushButton::clicked, row, [=] {
    const QString p = QFileDialog::getOpenFileName(parent, title, edit->text(), filter);
    if (!p.isEmpty()) edit->setText(p);
  });
  if (allow_dir) {
    auto* dir = new QPushButton(QObject::tr("Folder…"), row);
    h->addWidget(dir);
    QObject::connect(dir, &QPushButton::clicked, row, [=] {
      const QString p = QFileDialog::getExistingDirectory(parent, title, edit->text());
      if (!p.isEmpty()) edit->setText(p);
    });
  }
  return row;
}

}  // namespace

NewProjectDialog::NewProjectDialog(QWidget* parent)
    : QDialog(parent), log_(new QLineEdit(this)), map_(new QLineEdit(this)) {
  setWindowTitle(tr("New project from log + map"));
  auto* form = new QFormLayout(this);
  form->addRow(new QLabel(tr("A recorded log (CARMEN .log/.clf, TUM RGB-D folder or locstudio dataset folder) "
                             "and the ROS map_server map to localize in."),
                          this));
  form->addRow(tr("Log:"), PathRow(log_, this, tr("Log"), tr("Logs (*.log *.clf *.gz *.yaml);;All files (*)"), true));
  form->addRow(tr("Map:"), PathRow(map_, this, tr("Map"), tr("map_server YAML (*.yaml)"), false));
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, [this] {
    if (!QFileInfo::exists(logPath()) || !QFileInfo::exists(mapPath())) {
      setWindowTitle(tr("New project — both files must exist"));
      return;
    }
    accept();
  });
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  resize(560, 160);
}

QString NewProjectDialog::logPath() const { return log_->text().trimmed(); }
QString NewProjectDialog::mapPath() const { return map_->text().trimmed(); }

}  // namespace locstudio
