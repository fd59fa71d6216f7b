// StudioWindow's Help menu: the keyboard shortcuts (read from the menus'
// actions when shown, so the list cannot go stale), the README's studio
// section (compiled in as a Qt resource) and About with version and build.

#include <QAction>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFile>
#include <QHeaderView>
#include <QKeySequence>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QTableWidget>
#include <QTextBrowser>
#include <QVBoxLayout>
#include <QtGlobal>

#include "app/gui/studio_help.h"
#include "app/gui/studio_window.h"
#include "engine/report/manifest.h"

#ifndef LOCSTUDIO_BUILD_TYPE
#define LOCSTUDIO_BUILD_TYPE ""
#endif

namespace locstudio {
namespace {

void CollectShortcuts(const QMenu* menu, const QString& path, std::vector<ShortcutRow>* out) {
  for (const QAction* a : menu->actions()) {
    if (a->isSeparator()) continue;
    // An action whose text follows its state (Undo "mask") lists by its
    // stable name, given as a property (StudioWindow::buildMenus).
    const QVariant name = a->property("shortcut_name");
    const QString text = name.isValid() ? name.toString() : QString(a->text()).remove('&');
    if (a->menu()) {
      CollectShortcuts(a->menu(), path + " > " + text, out);
      continue;
    }
    QStringList keys;
    for (const QKeySequence& k : a->shortcuts()) keys << k.toString(QKeySequence::NativeText);
    if (!keys.isEmpty()) out->push_back({path, text, keys.join(", ")});
  }
}

QString CompilerText() {
#if defined(__clang__)
  return QStringLiteral("Clang " __clang_version__);
#elif defined(__GNUC__)
  return QStringLiteral("GCC " __VERSION__);
#else
  return QStringLiteral("unknown compiler");
#endif
}

// A non-modal dialog (the window keeps working), deleted when closed.
QDialog* ShowDialog(QWidget* parent, const QString& name, const QString& title, QWidget* body, QSize size) {
  auto* d = new QDialog(parent);
  d->setObjectName(name);
  d->setWindowTitle(title);
  d->setAttribute(Qt::WA_DeleteOnClose);
  auto* layout = new QVBoxLayout(d);
  body->setParent(d);
  layout->addWidget(body);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, d);
  QObject::connect(buttons, &QDialogButtonBox::rejected, d, &QDialog::close);
  layout->addWidget(buttons);
  d->resize(size);
  d->show();
  return d;
}

}  // namespace

std::vector<ShortcutRow> MenuShortcuts(const QMenuBar* bar) {
  std::vector<ShortcutRow> rows;
  for (const QAction* a : bar->actions()) {
    if (a->menu()) CollectShortcuts(a->menu(), QString(a->text()).remove('&'), &rows);
  }
  return rows;
}

QString StudioGuideMarkdown(const QString& readme) {
  const qsizetype start = readme.indexOf("\n## The studio");
  if (start < 0) return {};
  const qsizetype end = readme.indexOf("\n## ", start + 1);
  return readme.mid(start + 1, end < 0 ? -1 : end - start - 1).trimmed();
}

QString AboutText() {
  QString build = QString::fromUtf8(LOCSTUDIO_BUILD_TYPE);
  if (build.isEmpty()) build = QObject::tr("default");
  const QString git = QString::fromStdString(GitBuildId());
  return QObject::tr(
             "<h3>locstudio %1</h3>"
             "<p>Build maps, run and tune localization pipelines.</p>"
             "<p>Build: %2, %3, %4%5<br>Qt %6 (built against %7)</p>")
      .arg(QString::fromStdString(ProgramVersion()), build.toHtmlEscaped(), CompilerText().toHtmlEscaped(),
           QStringLiteral(__DATE__), git.isEmpty() ? QString() : ", " + git.toHtmlEscaped(), qVersion(),
           QT_VERSION_STR);
}

void StudioWindow::buildHelpMenu() {
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  QAction* keys = help->addAction(tr("&Keyboard shortcuts"), QKeySequence::HelpContents, this, [this] {
    const std::vector<ShortcutRow> rows = MenuShortcuts(menuBar());
    auto* table = new QTableWidget(static_cast<int>(rows.size()), 3);
    table->setObjectName("shortcuts");
    table->setHorizontalHeaderLabels({tr("Menu"), tr("Action"), tr("Keys")});
    table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table->verticalHeader()->hide();
    for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
      const ShortcutRow& row = rows[static_cast<std::size_t>(r)];
      table->setItem(r, 0, new QTableWidgetItem(row.menu));
      table->setItem(r, 1, new QTableWidgetItem(row.action));
      table->setItem(r, 2, new QTableWidgetItem(row.keys));
    }
    table->resizeColumnsToContents();
    table->horizontalHeader()->setStretchLastSection(true);
    ShowDialog(this, "shortcuts_dialog", tr("Keyboard shortcuts"), table, {680, 440});
  });
  keys->setObjectName("help_shortcuts");
  QAction* guide = help->addAction(tr("Studio &guide"), this, [this] {
    QFile file(":/locstudio/README.md");
    const QString md = file.open(QIODevice::ReadOnly) ? StudioGuideMarkdown(QString::fromUtf8(file.readAll())) : "";
    auto* text = new QTextBrowser;
    text->setObjectName("studio_guide");
    text->setOpenExternalLinks(true);
    if (md.isEmpty())
      text->setPlainText(tr("The studio guide is missing from this build (README.md's \"The studio\" section)."));
    else
      text->setMarkdown(md);
    ShowDialog(this, "studio_guide_dialog", tr("Studio guide"), text, {720, 560});
  });
  guide->setObjectName("help_guide");
  QAction* about = help->addAction(tr("&About locstudio"), this, [this] {
    auto* box = new QMessageBox(QMessageBox::Information, tr("About locstudio"), AboutText(), QMessageBox::Ok, this);
    box->setObjectName("about_dialog");
    box->setTextFormat(Qt::RichText);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
  });
  about->setObjectName("help_about");
}

}  // namespace locstudio
