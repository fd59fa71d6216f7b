#pragma once
// The subcommands of locstudio-batch. Each Register* adds its subcommand to
// the CLI11 app and stores the handler's exit code in *exit_code when run.

#include <memory>

namespace CLI {
class App;
}

namespace locstudio {
class LocalizerRegistry;
namespace plots {
class PlotRenderer;
}  // namespace plots
}  // namespace locstudio

namespace locstudio::batch {

// What main makes once and every subcommand shares.
struct BatchContext {
  std::shared_ptr<const LocalizerRegistry> registry;
  std::shared_ptr<const plots::PlotRenderer> plot_renderer;  // the report's plots (Qt Charts, offscreen)
};

void RegisterEvaluate(CLI::App& app, int* exit_code);
void RegisterInfo(CLI::App& app, int* exit_code);
void RegisterConvert(CLI::App& app, int* exit_code);
void RegisterDefaults(CLI::App& app, const BatchContext& context, int* exit_code);
void RegisterExample(CLI::App& app, int* exit_code);
void RegisterBuildMap(CLI::App& app, int* exit_code);
void RegisterLocalize(CLI::App& app, const BatchContext& context, int* exit_code);
void RegisterSimulate(CLI::App& app, int* exit_code);
void RegisterReport(CLI::App& app, const BatchContext& context, int* exit_code);
void RegisterRender(CLI::App& app, const BatchContext& context, int* exit_code);
void RegisterStudy(CLI::App& app, const BatchContext& context, int* exit_code);

}  // namespace locstudio::batch
