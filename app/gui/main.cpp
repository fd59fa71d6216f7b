// locstudio: the studio. `locstudio [PROJECT]` opens PROJECT (a preset
// folder, its scenario.yaml or project.yaml); without one, the default
// example project (projects/dynamic-corridor).
//
// `--screenshot FILE` opens the project, waits until its runs are done,
// writes the window to FILE (PNG) and exits: 0 on success, 1 when the
// project could not be opened or the image not written. With
// QT_QPA_PLATFORM=offscreen this needs no display and no GPU (the map view
// then draws through OSMesa).
//
// Without a display (no DISPLAY or WAYLAND_DISPLAY, and no platform chosen
// in QT_QPA_PLATFORM) the studio prints one line naming the headless ways
// (locstudio-batch, xvfb-run, the offscreen platform) and exits with 2,
// instead of Qt's abort.
//
// A PROJECT that cannot be opened is reported in the window and as one line
// on stderr ("locstudio: cannot open PROJECT: why").

#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>

#include <cstdio>
#include <cstdlib>

#include "app/gui/studio_window.h"
#include "engine/report/manifest.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/study_view.h"

namespace {

constexpr int kExitNoDisplay = 2;

bool HasDisplay() {
  const auto set = [](const char* name) {
    const char* v = std::getenv(name);
    return v != nullptr && v[0] != '\0';
  };
  return set("QT_QPA_PLATFORM") || set("DISPLAY") || set("WAYLAND_DISPLAY");
}

// Saves the window once the project has opened and every run has ended.
void ScreenshotWhenDone(locstudio::StudioWindow& window, const QString& file) {
  QObject::connect(&window, &locstudio::StudioWindow::projectOpened, &window,
                   [&window, file](bool ok, const QString& message) {
                     if (!ok) {
                       std::fprintf(stderr, "locstudio: %s\n", qPrintable(message));
                       QCoreApplication::exit(1);
                       return;
                     }
                     auto* poll = new QTimer(&window);
                     QObject::connect(poll, &QTimer::timeout, &window, [&window, file, poll] {
                       if (window.runManager()->isBusy()) return;
                       poll->stop();
                       bool saved = window.grab().save(file, "PNG");
                       if (QWidget* study = window.studyView(); saved && study != nullptr && study->isVisible()) {
                         QString other = file.endsWith(".png") ? file.chopped(4) : file;
                         other += "_study.png";
                         saved = study->grab().save(other, "PNG");
                         if (!saved) std::fprintf(stderr, "locstudio: cannot write %s\n", qPrintable(other));
                       }
                       if (!saved) std::fprintf(stderr, "locstudio: cannot write %s\n", qPrintable(file));
                       QCoreApplication::exit(saved ? 0 : 1);
                     });
                     poll->start(100);
                   });
}

// The project named on the command line: when it cannot be opened, one line
// on stderr naming it as well as the window's message box.
void ReportOpenFailure(locstudio::StudioWindow& window, const QString& project) {
  QObject::connect(
      &window, &locstudio::StudioWindow::projectOpened, &window,
      [project](bool ok, const QString& message) {
        if (ok) return;
        std::fprintf(stderr, "locstudio: cannot open %s: %s\n", qPrintable(project), qPrintable(message.simplified()));
      },
      Qt::SingleShotConnection);
}

}  // namespace

int main(int argc, char** argv) {
  if (!HasDisplay()) {
    std::fprintf(stderr,
                 "locstudio: no display (DISPLAY and WAYLAND_DISPLAY are unset); for headless work use "
                 "locstudio-batch, or run the studio under `xvfb-run locstudio` or with "
                 "QT_QPA_PLATFORM=offscreen\n");
    return kExitNoDisplay;
  }
  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  QSurfaceFormat::setDefaultFormat(format);
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName("locstudio");
  QCoreApplication::setApplicationName("locstudio");
  QCoreApplication::setApplicationVersion(QString::fromStdString(locstudio::ProgramVersion()));

  QCommandLineParser parser;
  parser.setApplicationDescription("locstudio: build maps, run and tune localization pipelines.");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("project", "A project.yaml, a scenario.yaml or a preset folder.", "[PROJECT]");
  const QCommandLineOption screenshot("screenshot", "Open PROJECT, wait for its runs, save the window as FILE, exit.",
                                      "FILE");
  parser.addOption(screenshot);
  const QCommandLineOption study("study",
                                 "Open the study folder DIR (locstudio-batch study) once PROJECT is open; with "
                                 "--screenshot its view is saved as FILE_study.png too.",
                                 "DIR");
  parser.addOption(study);
  parser.process(app);
  const QStringList args = parser.positionalArguments();
  const QString project = args.isEmpty() ? locstudio::StudioWindow::defaultProjectPath() : args.first();

  locstudio::StudioWindow window;
  if (parser.isSet(study)) {
    const QString dir = parser.value(study);
    // Once, with the project named on the command line; projects opened later keep the study as it is.
    QObject::connect(
        &window, &locstudio::StudioWindow::projectOpened, &window,
        [&window, dir](bool ok, const QString&) {
          if (!ok) return;
          const QString error = window.openStudy(dir);
          if (!error.isEmpty()) std::fprintf(stderr, "locstudio: study %s: %s\n", qPrintable(dir), qPrintable(error));
        },
        Qt::SingleShotConnection);
  }
  if (parser.isSet(screenshot)) {
    window.resize(1280, 800);
    ScreenshotWhenDone(window, parser.value(screenshot));
    window.show();
    window.openProject(project);
    return app.exec();
  }
  window.show();
  if (!window.offerRecovery()) {
    ReportOpenFailure(window, project);
    window.openProject(project);
  }
  return app.exec();
}
