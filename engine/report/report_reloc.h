#pragma once
// INTERNAL to engine/report: the report's "Relocalization" section. For
// each run with relocalization attempts: the table of every attempt (also
// relocalizations_<run>.csv), an explainer figure (reloc_explain.h) for each
// accepted attempt and the first refused ones (reloc_<run>_<i>.png, i the
// attempt's index in the run, at most kRelocFigureCap per run), and a plot
// of T_pose against d_pose per attempt (plots/reloc_judgement_<run>.png).

#include <functional>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/plot/plot_renderer.h"
#include "engine/project/session.h"
#include "engine/report/report_html.h"

namespace locstudio {

inline constexpr std::size_t kRelocFigureCap = 6;
// A run's table of attempts is folded (<details>) when longer than this.
inline constexpr std::size_t kRelocTableOpenRows = 30;

// Writes a file of the report (name relative to its folder).
using ReportWriteFn = std::function<Status(const std::string& name, const std::string& bytes)>;

// The section's HTML (empty when no run has attempts); files through `write`.
Expected<std::string> BuildRelocSection(const Session& session, const std::vector<const PipelineRun*>& runs,
                                        const plots::PlotRenderer& plot_renderer, bool embed_images,
                                        const ReportWriteFn& write);

}  // namespace locstudio
