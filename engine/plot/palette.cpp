#include "engine/plot/palette.h"

#include <algorithm>
#include <set>

namespace locstudio {

std::uint32_t RunRgb(std::size_t slot) { return kRunRgb[slot % kRunRgb.size()]; }

std::size_t PipelineSlot(const std::vector<std::string>& project_pipelines, const std::string& name) {
  const auto it = std::find(project_pipelines.begin(), project_pipelines.end(), name);
  if (it != project_pipelines.end()) return static_cast<std::size_t>(it - project_pipelines.begin());
  std::uint32_t h = 2166136261u;
  for (unsigned char c : name) h = (h ^ c) * 16777619u;
  return project_pipelines.size() + h % kRunRgb.size();
}

std::vector<std::size_t> AssignRunSlots(const std::vector<std::size_t>& preferred) {
  const std::set<std::size_t> wanted(preferred.begin(), preferred.end());
  std::set<std::size_t> held;
  std::vector<std::size_t> out;
  out.reserve(preferred.size());
  std::size_t next_free = 0;
  for (std::size_t p : preferred) {
    if (held.insert(p).second) {
      out.push_back(p);
      continue;
    }
    while (wanted.count(next_free) != 0 || held.count(next_free) != 0) ++next_free;
    held.insert(next_free);
    out.push_back(next_free);
  }
  return out;
}

}  // namespace locstudio
