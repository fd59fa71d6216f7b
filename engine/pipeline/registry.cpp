#include "engine/pipeline/registry.h"

namespace locstudio {

void LocalizerRegistry::Add(LocalizerEntry entry) { entries_.push_back(std::move(entry)); }

const LocalizerEntry* LocalizerRegistry::Find(const std::string& name) const {
  for (const auto& e : entries_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::vector<std::string> LocalizerRegistry::Names() const {
  std::vector<std::string> names;
  for (const auto& e : entries_) names.push_back(e.name);
  return names;
}

Expected<std::unique_ptr<LocalizerFactory>> LocalizerRegistry::MakeFactory(const std::string& name) const {
  const LocalizerEntry* e = Find(name);
  if (e == nullptr) {
    std::string known;
    for (const auto& n : Names()) known += (known.empty() ? "" : ", ") + n;
    return InvalidArgument("unknown pipeline '" + name + "' (known: " + known + ")");
  }
  return e->make_factory();
}

}  // namespace locstudio
