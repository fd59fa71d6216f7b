#pragma once
// EmptyStateHint: what the map view shows while no project is open — how
// to open one (Ctrl+O) or make one from a log and a map (Ctrl+N), and the
// recent projects as links. StudioWindow puts it over the map view and
// hides it once a project opens.

#include <QStringList>
#include <QWidget>

class QVBoxLayout;

namespace locstudio {

class EmptyStateHint : public QWidget {
  Q_OBJECT

 public:
  explicit EmptyStateHint(QWidget* parent = nullptr);
  // One link per path, most recent first; "No recent projects" when empty.
  void setRecent(const QStringList& paths);

 signals:
  void openRequested();
  void newRequested();
  void recentRequested(const QString& path);

 private:
  QVBoxLayout* recent_;
};

}  // namespace locstudio
