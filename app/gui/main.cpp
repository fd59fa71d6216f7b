// locstudio: the studio. `locstudio [PROJECT]` opens PROJECT (a preset
// folder, its scenario.yaml or project.yaml); without one, the default
// example project (projects/dynamic-corridor).

#include <QApplication>
#include <QSurfaceFormat>

#include "app/gui/studio_window.h"

int main(int argc, char** argv) {
  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  QSurfaceFormat::setDefaultFormat(format);
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName("locstudio");
  QCoreApplication::setApplicationName("locstudio");
  QCoreApplication::setApplicationVersion("0.1.0");

  locstudio::StudioWindow window;
  window.show();
  const QStringList args = QCoreApplication::arguments();
  if (!window.offerRecovery()) {
    window.openProject(args.size() > 1 ? args.at(1) : locstudio::StudioWindow::defaultProjectPath());
  }
  return app.exec();
}
