#include "widgets/studio/run_compare.h"

#include <algorithm>

#include "engine/project/pipeline_run.h"
#include "widgets/studio/run_job.h"

namespace locstudio {

namespace {

std::string SectionOf(const std::string& key) { return key.substr(0, key.find('.')); }

const std::string* Find(const ParamValues& values, const std::string& key) {
  for (const auto& [k, v] : values) {
    if (k == key) return &v;
  }
  return nullptr;
}

void AddColumn(std::size_t column, std::size_t columns, const std::string& group, const ParamValues& values,
               std::vector<ParameterTable::Row>* rows) {
  for (const auto& entry : values) {
    const std::string& key = entry.first;
    auto it = std::find_if(rows->begin(), rows->end(),
                           [&](const ParameterTable::Row& r) { return r.group == group && r.key == key; });
    if (it == rows->end()) {
      rows->push_back({group, key, std::vector<std::string>(columns), false});
      it = std::prev(rows->end());
    }
    it->values[column] = entry.second;
  }
}

}  // namespace

Expected<ParamValues> EffectiveParameters(const LocalizerRegistry& registry, const PipelineSpec& spec) {
  LS_ASSIGN_OR_RETURN(auto factory, MakeConfiguredFactory(registry, spec));
  ParamValues out;
  for (const ConfigView& view : factory->Parameters()) {
    for (const BoundField& field : view.fields())
      out.emplace_back(view.section() + "." + field.info->key, view.GetText(field));
  }
  return out;
}

std::string SeedText(const RunRecord& run) {
  if (!run.isSeedGroup()) return std::to_string(run.seed);
  const std::string range =
      std::to_string(run.seed_runs.front()->seed) + "–" + std::to_string(run.seed_runs.back()->seed);
  return run.seed_runs.size() == 1 + run.seed_runs.back()->seed - run.seed_runs.front()->seed
             ? range
             : range + " (" + std::to_string(run.seed_runs.size()) + " seeds)";
}

std::string ParameterDiff(const RunRecord& baseline, const RunRecord& run) {
  std::vector<std::string> parts;
  if (baseline.pipeline != run.pipeline) parts.push_back("pipeline " + baseline.pipeline + "→" + run.pipeline);
  std::string last_section;
  for (const auto& [key, value] : run.params) {
    const std::string* before = Find(baseline.params, key);
    if (before == nullptr || *before == value) continue;
    const std::string section = SectionOf(key);
    const std::string name = section == last_section ? key.substr(section.size() + 1) : key;
    last_section = section;
    parts.push_back(name + " " + *before + "→" + value);
  }
  if (SeedText(baseline) != SeedText(run)) parts.push_back("seed " + SeedText(baseline) + "→" + SeedText(run));
  if (parts.empty()) return "same parameters";
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : ", ") + p;
  return out;
}

int ParameterTable::differing() const {
  return static_cast<int>(std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.differs; }));
}

ParameterTable CompareParameters(const std::vector<std::string>& columns, const std::vector<ColumnValues>& values,
                                 const std::vector<std::string>& group_order) {
  ParameterTable table;
  table.columns = columns;
  std::vector<std::string> groups = group_order;
  for (const ColumnValues& c : values) {
    for (const auto& [group, list] : c) {
      if (std::find(groups.begin(), groups.end(), group) == groups.end()) groups.push_back(group);
    }
  }
  for (const std::string& group : groups) {
    for (std::size_t c = 0; c < values.size(); ++c) {
      const auto it = values[c].find(group);
      if (it != values[c].end()) AddColumn(c, columns.size(), group, it->second, &table.rows);
    }
  }
  for (auto& row : table.rows) {
    row.differs = std::adjacent_find(row.values.begin(), row.values.end(), std::not_equal_to<>()) != row.values.end();
  }
  return table;
}

ParameterTable CompareRuns(const std::vector<const RunRecord*>& runs) {
  std::vector<std::string> columns;
  std::vector<ColumnValues> values;
  for (const RunRecord* r : runs) {
    columns.push_back("#" + std::to_string(r->id) + " " + r->pipeline);
    ParamValues v{{"pipeline", r->pipeline}, {"seed", SeedText(*r)}, {"map", r->map_revision}};
    v.insert(v.end(), r->params.begin(), r->params.end());
    values.push_back({{"", std::move(v)}});
  }
  return CompareParameters(columns, values);
}

std::string DifferencesText(const ParameterTable& table) {
  std::string out, group = "\n";
  for (const auto& row : table.rows) {
    if (!row.differs) continue;
    if (row.group != group && !row.group.empty()) out += row.group + ":\n";
    const std::string indent = row.group.empty() ? "" : "  ";
    group = row.group;
    std::string values;
    for (const auto& v : row.values) values += (values.empty() ? "" : " | ") + (v.empty() ? "–" : v);
    out += indent + row.key + ": " + values + "\n";
  }
  if (!out.empty()) out.pop_back();
  return out;
}

}  // namespace locstudio
