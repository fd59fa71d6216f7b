#include "widgets/studio/batch_command.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string_view>

namespace locstudio {

namespace {

std::string OutDir(const std::string& stem, const std::string& suffix) {
  std::string out = "out/" + stem + (suffix.empty() ? "" : "-" + suffix);
  std::replace_if(
      out.begin() + 4, out.end(), [](char c) { return c == '/' || c == ' '; }, '_');
  return out;
}

std::string LocalizeCommand(const BatchCommandInputs& in, const PipelineSpec& spec) {
  std::string cmd = "locstudio-batch localize " + ShellQuote(in.log_path) + " --map " + ShellQuote(in.map_path) +
                    " --pipeline " + ShellQuote(spec.pipeline) + " --seed " + std::to_string(spec.seed);
  if (!spec.init.empty()) cmd += " --init " + ShellQuote(spec.init);
  for (const ParamSetting& p : spec.params) cmd += " --set " + ShellQuote(p.section + "." + p.key + "=" + p.value);
  return cmd + " --out " + ShellQuote(OutDir(spec.name, ""));
}

}  // namespace

std::string ShellQuote(const std::string& text) {
  const bool plain = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) ||
           std::string_view("_./:=,+-@%").find(c) != std::string_view::npos;
  });
  if (plain) return text;
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

Expected<std::string> BatchCommand(const BatchCommandInputs& in) {
  if (!in.project_file.empty()) {
    const std::string stem = std::filesystem::path(in.project_file).parent_path().filename().string();
    std::string cmd = "locstudio-batch report " + ShellQuote(in.project_file);
    if (!in.param_set.empty()) cmd += " --param-set " + ShellQuote(in.param_set);
    return cmd + " --out " + ShellQuote(OutDir(stem.empty() ? "report" : stem, in.param_set));
  }
  if (in.log_path.empty()) {
    return InvalidArgument(
        "the batch tool runs projects: this preset has no project.yaml (the presets in projects/ do)");
  }
  if (in.masked) {
    return InvalidArgument("localize has no mask: to reproduce runs on a masked map, run them from a project.yaml");
  }
  if (in.specs.empty()) return InvalidArgument("no pipeline is ticked");
  std::string out;
  for (const PipelineSpec& spec : in.specs) out += (out.empty() ? "" : "\n") + LocalizeCommand(in, spec);
  return out;
}

}  // namespace locstudio
