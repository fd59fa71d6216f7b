// locstudio-batch: the locstudio engine from the command line.
//
// Qt appears here only to draw the report's plots: main makes the one
// QApplication, on the offscreen platform unless the user chose one (so no
// display is needed), and hands the engine a Qt Charts PlotRenderer.

#include <CLI/CLI.hpp>
#include <QtWidgets/QApplication>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <string>

#include "app/batch/commands.h"
#include "app/batch/exit_codes.h"
#include "app/batch/interrupt.h"
#include "engine/core/status.h"
#include "engine/pipeline/default_registry.h"
#include "widgets/plots/qt_plot_renderer.h"

namespace locstudio::batch {

int ExitCodeFor(const Status& status) {
  switch (status.code()) {
    case StatusCode::kOk: return kExitOk;
    case StatusCode::kInvalidArgument: return kExitUsageError;
    case StatusCode::kUnreadable:  // an input we cannot read, or whose data cannot give what was asked
    case StatusCode::kDataError: return kExitInputError;
    case StatusCode::kIoError: return kExitOutputError;
    case StatusCode::kInternal: return kExitInternalError;
    default: return kExitInputError;
  }
}

// QT_QPA_PLATFORM=offscreen unless the user set a platform, and a private
// runtime folder when there is none (Qt warns on stderr without one).
void PrepareQtEnvironment() {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  if (qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR")) {
    const std::string dir = "/tmp/runtime-" + std::to_string(getuid());
    mkdir(dir.c_str(), 0700);
    qputenv("XDG_RUNTIME_DIR", QByteArray::fromStdString(dir));
  }
}

}  // namespace locstudio::batch

namespace {

int Run(int argc, char** argv) {
  using namespace locstudio::batch;
  CLI::App app{"locstudio-batch: build maps, run and evaluate robot localization, headless."};
  app.footer(kExitCodeHelp);
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("locstudio-batch ") + LOCSTUDIO_VERSION);
  int exit_code = kExitOk;
  // Qt sees only the program name: its own options (-platform, -style, ...)
  // are not taken out of our command line.
  PrepareQtEnvironment();
  int qt_argc = 1;
  char* qt_argv[] = {argv[0], nullptr};
  QApplication qt_app(qt_argc, qt_argv);
  auto plot_renderer = locstudio::plots::QtPlotRenderer::Create();
  if (!plot_renderer.ok()) {
    std::fprintf(stderr, "locstudio-batch: %s\n", plot_renderer.status().ToString().c_str());
    return kExitInternalError;
  }
  BatchContext context;
  context.registry = std::make_shared<const locstudio::LocalizerRegistry>(locstudio::MakeDefaultRegistry());
  context.plot_renderer = std::move(*plot_renderer);
  RegisterEvaluate(app, &exit_code);
  RegisterInfo(app, &exit_code);
  RegisterConvert(app, &exit_code);
  RegisterDefaults(app, context, &exit_code);
  RegisterExample(app, &exit_code);
  RegisterBuildMap(app, &exit_code);
  RegisterLocalize(app, context, &exit_code);
  RegisterSimulate(app, &exit_code);
  RegisterReport(app, context, &exit_code);
  RegisterRender(app, context, &exit_code);
  RegisterStudy(app, context, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsageError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "locstudio-batch: internal error: %s\n", e.what());
    return kExitInternalError;
  }
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  locstudio::batch::HandleInterrupts();
  return locstudio::batch::ExitCodeUnlessInterrupted(Run(argc, argv));
}
