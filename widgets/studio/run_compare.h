#pragma once
// Comparing runs and parameter sets by their values (Qt-free): every
// parameter of a pipeline as "section.key" -> value, the short diff the runs
// table shows against its baseline ("amcl.alpha1 0.2→0.6, max_particles
// 2000→500, seed 1→7"), and the value-per-column table the Compare dialogs
// show, each row marked when its values differ.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/status.h"
#include "engine/pipeline/registry.h"
#include "engine/project/project.h"

namespace locstudio {

struct RunRecord;

// "section.key" -> value, in field-table order.
using ParamValues = std::vector<std::pair<std::string, std::string>>;

// Every parameter of `spec` (its params over the pipeline's defaults).
Expected<ParamValues> EffectiveParameters(const LocalizerRegistry& registry, const PipelineSpec& spec);

// What differs in `run` from `baseline`: the pipeline, the parameters (the
// section named once for consecutive keys of one section) and the seed(s);
// "same parameters" when nothing does.
std::string ParameterDiff(const RunRecord& baseline, const RunRecord& run);

// The seeds of a record: "7", or "1–5" for a run over seeds 1 to 5 ("1–5
// (4 seeds)" when one of them failed).
std::string SeedText(const RunRecord& run);

struct ParameterTable {
  struct Row {
    std::string group;                // the pipeline (a parameter set's) or "" (runs: the section says it)
    std::string key;                  // section.key
    std::vector<std::string> values;  // one per column; "" where the column has no such parameter
    bool differs = false;
  };
  std::vector<std::string> columns;
  std::vector<Row> rows;
  int differing() const;
};

// One column's values by group (pipeline name, or "" for one group).
using ColumnValues = std::map<std::string, ParamValues>;

// Rows in the order the keys first appear (groups in `group_order`, then
// any others); a row differs when its values are not all equal.
ParameterTable CompareParameters(const std::vector<std::string>& columns, const std::vector<ColumnValues>& values,
                                 const std::vector<std::string>& group_order = {});

// The runs' parameters, seeds and maps side by side (columns "#3 amcl").
ParameterTable CompareRuns(const std::vector<const RunRecord*>& runs);

// The differing rows as text, one per line: "amcl.alpha1: 0.2 | 0.6", under
// a "pipeline:" line per group when there are groups.
std::string DifferencesText(const ParameterTable& table);

}  // namespace locstudio
