// locstudio-batch: the locstudio engine from the command line.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "app/batch/commands.h"
#include "app/batch/exit_codes.h"
#include "engine/core/status.h"
#include "engine/pipeline/default_registry.h"

namespace locstudio::batch {

int ExitCodeFor(const Status& status) {
  switch (status.code()) {
    case StatusCode::kOk: return kExitOk;
    case StatusCode::kInvalidArgument: return kExitUsageError;
    case StatusCode::kIoError: return kExitOutputError;
    case StatusCode::kInternal: return kExitInternalError;
    default: return kExitInputError;
  }
}

}  // namespace locstudio::batch

int main(int argc, char** argv) {
  using namespace locstudio::batch;
  CLI::App app{"locstudio-batch: build maps, run and evaluate robot localization, headless."};
  app.footer(kExitCodeHelp);
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("locstudio-batch ") + LOCSTUDIO_VERSION);
  int exit_code = kExitOk;
  BatchContext context;
  context.registry = std::make_shared<const locstudio::LocalizerRegistry>(locstudio::MakeDefaultRegistry());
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
