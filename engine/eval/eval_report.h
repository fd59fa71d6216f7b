#pragma once
// Evaluation results as text: JSON for tools, Markdown / CSV / LaTeX tables
// for reports. Strings only; writing them is the caller's business.

#include <string>

#include "engine/eval/evaluation.h"

namespace locstudio {

// {"gt": ..., "estimate": ..., "config": {...},
//  "ate": {"pairs", "rmse_m", "mean_m", "median_m", "std_m", "min_m", "max_m", "sse_m2",
//          "rotation_deg": {...}, "alignment": {...}},
//  "rpe": {"pairs", "rmse_m", ..., "rotation_deg": {...}},
//  "ate_table" / "rpe_table": {"max", "mean", "rms", "sse", "count"},
//  "gt_points": {"matched", "rmse_x_m", "rmse_y_m", "rmse_yaw_deg", "rmse_xy_m", "points": [...]}}
// With include_per_pair, "ate" and "rpe" also carry the per-pair stamps and errors.
std::string ToJson(const EvaluationResult& r, bool include_per_pair = false);

// The metric table (one row per metric: pairs rmse mean median std min max),
// the MAX/MEAN/RMS/SSE table and, when present, the GT-point table.
std::string ToMarkdownTable(const EvaluationResult& r);
// One tidy table: metric,unit,count,rmse,mean,median,std,min,max,sse.
std::string ToCsvTable(const EvaluationResult& r);
// tabular environments of the same tables as the Markdown.
std::string ToLatexTable(const EvaluationResult& r);

}  // namespace locstudio
