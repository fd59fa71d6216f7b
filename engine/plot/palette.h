#pragma once
// The run palette: one set of colours for the studio (map view
// trajectories, plots, runs-table swatches) and the batch report (plots,
// map image legend), as 0xRRGGBB values (plots::Color::Hex and Rgba::Hex
// take them).
//
// The choice: Tableau 10 without its green and its red. Ground truth is
// always green (kGroundTruthRgb); errors and thresholds (GT-point error
// vectors, the scan, threshold lines) are red (kErrorRgb); no run gets
// either. A run's colour is a function of its identity, the position of its
// pipeline entry in the project (project order): slot i is kRunRgb[i % 8].
// Showing or hiding runs, or a run failing, recolours no other run. Two runs
// of one pipeline shown together (a re-run in the studio) would share the
// slot: AssignRunSlots gives the later one the first slot no shown run
// prefers, so runs shown together never share a colour while the eight last.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace locstudio {

inline constexpr std::uint32_t kGroundTruthRgb = 0x2ca02c;  // green
inline constexpr std::uint32_t kErrorRgb = 0xd62728;        // red
inline constexpr std::array<std::uint32_t, 8> kRunRgb = {0x1f77b4, 0xff7f0e, 0x9467bd, 0x8c564b,
                                                         0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};

// The colour of run slot `slot` (cycled past eight).
std::uint32_t RunRgb(std::size_t slot);

// The slot of a pipeline named `name` among the project's pipeline entry
// names (in project order); a name not in the project hashes (FNV-1a) into
// the slots after them.
std::size_t PipelineSlot(const std::vector<std::string>& project_pipelines, const std::string& name);

// Slots for runs shown together, given each one's preferred slot (its
// pipeline's): the first run preferring a slot keeps it, a later one takes
// the lowest slot that no run prefers and none holds yet.
std::vector<std::size_t> AssignRunSlots(const std::vector<std::size_t>& preferred);

}  // namespace locstudio
