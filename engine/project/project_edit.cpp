// Save's keys of a project file, edited in place (see project_edit.h).

#include "engine/project/project_edit.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "engine/core/parse.h"
#include "engine/core/yaml_keys.h"
#include "engine/core/yaml_text_edit.h"

namespace locstudio {

namespace {

struct Edit {
  ProjectKeyChange change;
  YamlPath path;
};

std::string ScalarAt(const YAML::Node& root, const char* section, const char* key) {
  if (!root.IsMap() || !root[section] || !root[section].IsMap()) return "";
  const YAML::Node v = root[section][key];
  return v && v.IsScalar() ? v.Scalar() : "";
}

std::string EveryText(const ProjectGtPoints& gt) {
  if (gt.every_s <= 0) return "";
  ProjectGtPoints copy = gt;
  ConfigView view = Bind("ground_truth_points", copy);
  return view.GetText(*view.Find("every"));
}

// The flat keys Save owns, as the file has them and as `to` has them.
void FlatEdits(const YAML::Node& root, const Project& to, std::vector<Edit>* out) {
  struct Key {
    const char* section;
    const char* key;
    std::string after;
  };
  const Key keys[] = {{"map", "file", to.map.file},
                      {"map", "file_sha256", to.map.file_sha256},
                      {"map", "mask", to.map.mask},
                      {"map", "mask_sha256", to.map.mask_sha256},
                      {"map", "build", to.map.build},
                      {"ground_truth_points", "file", to.gt_points.file},
                      {"ground_truth_points", "file_sha256", to.gt_points.file_sha256},
                      {"ground_truth_points", "every", EveryText(to.gt_points)}};
  for (const Key& k : keys) {
    const std::string before = ScalarAt(root, k.section, k.key);
    if (before == k.after) continue;
    if (std::string(k.key) == "every") {  // the same number spelled otherwise is no change
      const auto b = ParseDouble(before.empty() ? "0" : before);
      if (b && *b == to.gt_points.every_s) continue;
    }
    out->push_back({{std::string(k.section) + "." + k.key, before, k.after, ""}, {{k.section}, {k.key}}});
  }
}

// The path of parameter `key` (dotted when nested) under `section` as the
// text spells it: written dotted, nested, or a mix; the dotted spelling
// when the text has none.
YamlPath ParamPath(const YamlTextEditor& text, YamlPath section_path, const std::string& key) {
  std::vector<std::string> parts;
  for (std::size_t b = 0, e; b <= key.size(); b = e + 1) {
    e = key.find('.', b);
    if (e == std::string::npos) e = key.size();
    parts.push_back(key.substr(b, e - b));
  }
  const std::size_t gaps = parts.size() - 1;
  for (unsigned long mask = 0; gaps < 16 && mask < (1ul << gaps); ++mask) {  // bit g set: split at gap g
    YamlPath path = section_path;
    std::string step = parts[0];
    for (std::size_t g = 0; g < gaps; ++g) {
      if ((mask >> g) & 1ul) {
        path.push_back({step});
        step = parts[g + 1];
      } else {
        step += "." + parts[g + 1];
      }
    }
    path.push_back({step});
    if (text.Has(path)) return path;
  }
  section_path.push_back({key});
  return section_path;
}

Status ParamEdits(const YAML::Node& root, const std::string& file, std::string_view text, const Project& to,
                  std::vector<Edit>* out) {
  const YAML::Node pipelines = root.IsMap() ? root["pipelines"] : YAML::Node();
  const std::size_t count = pipelines && pipelines.IsSequence() ? pipelines.size() : 0;
  if (count != to.pipelines.size()) {
    return ParseError(file, pipelines ? YamlLine(pipelines) : 0,
                      "the file lists " + std::to_string(count) + " pipelines, the project " +
                          std::to_string(to.pipelines.size()) + ": their parameters are not saved in place");
  }
  const YamlTextEditor editor{std::string(text)};
  for (std::size_t i = 0; i < count; ++i) {
    const PipelineSpec& spec = to.pipelines[i];
    const std::string where = "pipelines[" + std::to_string(i) + "].params";
    const YamlPath params_path{{"pipelines"}, YamlStep::Item(static_cast<int>(i)), {"params"}};
    struct Leaf {
      std::string section, key, value;
    };
    std::vector<Leaf> before;
    const YAML::Node params = pipelines[i].IsMap() ? pipelines[i]["params"] : YAML::Node();
    if (params && params.IsMap()) {
      LS_RETURN_IF_ERROR(
          ForEachYamlKey(params, file, where, [&](const YAML::Node&, const std::string& section, const YAML::Node& sv) {
            return ForEachYamlLeaf(sv, file, where + "." + section,
                                   [&](const YAML::Node&, const std::string& key, const YAML::Node& v) {
                                     before.push_back({section, key, v.Scalar()});
                                     return Status::Ok();
                                   });
          }));
    }
    const auto change = [&](const std::string& section, const std::string& key, const std::string& b,
                            const std::string& a) {
      YamlPath section_path = params_path;
      section_path.push_back({section});
      out->push_back({{where + "." + section + "." + key, b, a, spec.name}, ParamPath(editor, section_path, key)});
    };
    for (const ParamSetting& p : spec.params) {
      const Leaf* had = nullptr;
      for (const Leaf& l : before) had = l.section == p.section && l.key == p.key ? &l : had;
      if (had == nullptr || had->value != p.value) change(p.section, p.key, had ? had->value : "", p.value);
    }
    const YAML::Node seed = pipelines[i].IsMap() ? pipelines[i]["seed"] : YAML::Node();
    const std::string seed_before = seed && seed.IsScalar() ? seed.Scalar() : "";
    const std::string seed_after = std::to_string(spec.seed);
    if (seed_before != seed_after && !(seed_before.empty() && spec.seed == PipelineSpec().seed)) {
      YamlPath seed_path = params_path;
      seed_path.back() = {"seed"};
      out->push_back({{"pipelines[" + std::to_string(i) + "].seed", seed_before, seed_after, spec.name}, seed_path});
    }
    std::vector<std::string> emptied;  // sections left with no parameter go whole (an empty one reads as null)
    for (const Leaf& l : before) {
      bool kept = false, section_kept = false;
      for (const ParamSetting& p : spec.params) {
        kept = kept || (l.section == p.section && l.key == p.key);
        section_kept = section_kept || l.section == p.section;
      }
      if (kept) continue;
      change(l.section, l.key, l.value, "");
      if (section_kept) continue;
      out->back().path.resize(params_path.size() + 1);
      if (std::find(emptied.begin(), emptied.end(), l.section) != emptied.end()) out->back().path.clear();
      emptied.push_back(l.section);
    }
  }
  return Status::Ok();
}

Expected<std::vector<Edit>> Edits(std::string_view text, const std::string& file, const Project& to) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    return ParseError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "invalid YAML: " + e.msg);
  }
  std::vector<Edit> out;
  FlatEdits(root, to, &out);
  LS_RETURN_IF_ERROR(ParamEdits(root, file, text, to, &out));
  return out;
}

}  // namespace

Expected<std::vector<ProjectKeyChange>> ProjectFileChanges(std::string_view text, const std::string& file,
                                                           const Project& to) {
  LS_ASSIGN_OR_RETURN(const std::vector<Edit> edits, Edits(text, file, to));
  std::vector<ProjectKeyChange> out;
  for (const Edit& e : edits) out.push_back(e.change);
  return out;
}

Expected<std::string> EditProjectText(std::string_view text, const std::string& file, const Project& to) {
  LS_ASSIGN_OR_RETURN(const std::vector<Edit> edits, Edits(text, file, to));
  YamlTextEditor editor{std::string(text)};
  for (const Edit& e : edits) {
    if (e.path.empty()) continue;  // its section goes whole
    const Status s = e.change.after.empty() ? editor.Remove(e.path) : editor.Set(e.path, e.change.after);
    if (!s.ok()) return InvalidArgument(file + ": " + e.change.key + " not saved in place: " + s.message());
  }
  LS_ASSIGN_OR_RETURN(const std::vector<Edit> left, Edits(editor.text(), file, to));
  if (!left.empty()) {
    return InvalidArgument(file + ": " + left[0].change.key + " does not read back as saved after the edit ('" +
                           left[0].change.before + "', expected '" + left[0].change.after + "')");
  }
  return editor.text();
}

std::string DescribeChange(const ProjectKeyChange& c) {
  const std::string key = c.pipeline.empty() ? c.key : c.key + " (" + c.pipeline + ")";
  if (c.before.empty()) return key + ": " + c.after + " (added)";
  if (c.after.empty()) return key + ": " + c.before + " (removed)";
  return key + ": " + c.before + " -> " + c.after;
}

}  // namespace locstudio
