#include "app/gui/empty_state_hint.h"

#include <QDir>
#include <QFileInfo>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

namespace locstudio {
namespace {

// A flat button drawn as a link: a real button for the keyboard and tests.
QPushButton* LinkButton(const QString& text, const QString& name, QWidget* parent) {
  auto* b = new QPushButton(text, parent);
  b->setObjectName(name);
  b->setFlat(true);
  b->setCursor(Qt::PointingHandCursor);
  b->setStyleSheet(
      "QPushButton { color: #1f5fbf; text-align: left; border: none; padding: 2px 0; }"
      "QPushButton:hover { text-decoration: underline; }");
  return b;
}

}  // namespace

EmptyStateHint::EmptyStateHint(QWidget* parent) : QWidget(parent), recent_(new QVBoxLayout) {
  setObjectName("empty_state");
  setAttribute(Qt::WA_StyledBackground);
  setStyleSheet(
      "locstudio--EmptyStateHint { background: rgba(255, 255, 255, 235); border: 1px solid #c8ccd2;"
      " border-radius: 6px; }");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(24, 18, 24, 18);
  auto* title = new QLabel(tr("<b>No project open</b>"), this);
  layout->addWidget(title);
  QPushButton* open = LinkButton(tr("Open a project… (Ctrl+O)"), "open", this);
  QPushButton* create = LinkButton(tr("New project from log + map… (Ctrl+N)"), "new", this);
  connect(open, &QPushButton::clicked, this, &EmptyStateHint::openRequested);
  connect(create, &QPushButton::clicked, this, &EmptyStateHint::newRequested);
  layout->addWidget(open);
  layout->addWidget(create);
  layout->addSpacing(8);
  layout->addWidget(new QLabel(tr("Recent projects:"), this));
  recent_->setContentsMargins(12, 0, 0, 0);
  recent_->setSpacing(0);
  layout->addLayout(recent_);
  setRecent({});
}

void EmptyStateHint::setRecent(const QStringList& paths) {
  while (QLayoutItem* item = recent_->takeAt(0)) {
    delete item->widget();
    delete item;
  }
  if (paths.isEmpty()) {
    auto* none = new QLabel(tr("No recent projects"), this);
    none->setStyleSheet("color: #666");
    recent_->addWidget(none);
  }
  for (const QString& p : paths) {
    // The project's folder name first, the full path after it.
    const QFileInfo info(p);
    const QString name = info.fileName() == "project.yaml" || info.fileName() == "scenario.yaml" ? info.dir().dirName()
                                                                                                 : info.fileName();
    QPushButton* b = LinkButton(name + "  —  " + p, "recent", this);
    b->setToolTip(p);
    connect(b, &QPushButton::clicked, this, [this, p] { emit recentRequested(p); });
    recent_->addWidget(b);
  }
  adjustSize();
}

}  // namespace locstudio
