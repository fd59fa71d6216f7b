#pragma once
// INTERNAL to engine/report: the index.html page from prepared parts.

#include <string>
#include <vector>

#include "engine/project/session.h"
#include "engine/report/manifest.h"
#include "engine/report/metrics.h"
#include "engine/report/seed_table.h"

namespace locstudio {

struct HtmlImage {
  std::string file;  // relative to the report folder
  std::string caption;
  std::string section;  // "map", "layers", "errors", "gt_points", "health"
  std::string png;      // the bytes, for embedding (may be empty: referenced only)
  int width_px = 0;
  int height_px = 0;
};

struct HtmlReport {
  std::string title;
  const Session* session = nullptr;
  std::vector<const PipelineRun*> runs;  // per project pipeline (null: failed)
  std::vector<std::string> run_errors;   // per project pipeline, why it failed
  std::vector<bool> reused;
  std::vector<PipelineMetrics> metrics;
  const Manifest* manifest = nullptr;
  const Comparison* comparison = nullptr;  // null: no comparison
  double regression_pct = 0.0;
  std::vector<HtmlImage> images;
  bool embed_images = true;
  std::string generated;             // UTC time text
  const SeedTable* seeds = nullptr;  // the table over seeds, or null
  std::string reloc_html;            // the relocalization section's body (report_reloc.h); empty: none
};

std::string BuildIndexHtml(const HtmlReport& report);

// A <figure> of `img`, its bytes inlined when `embed` and present.
std::string FigureHtml(const HtmlImage& img, bool embed);

std::string HtmlEscape(const std::string& text);
std::string Base64(const std::string& bytes);

}  // namespace locstudio
