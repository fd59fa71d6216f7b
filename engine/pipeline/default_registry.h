#pragma once
// The registry of every built-in localization pipeline.

#include "engine/pipeline/registry.h"

namespace locstudio {

// mcl, amcl, emcl2, lidar_odom.
LocalizerRegistry MakeDefaultRegistry();

}  // namespace locstudio
