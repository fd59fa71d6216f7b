#pragma once
// The registry of every pipeline, made once per test binary and shared, as
// a front end shares one with every session it opens.

#include <memory>

#include "engine/pipeline/default_registry.h"

namespace locstudio::testing {

inline std::shared_ptr<const LocalizerRegistry> Registry() {
  static const auto registry = std::make_shared<const LocalizerRegistry>(MakeDefaultRegistry());
  return registry;
}

}  // namespace locstudio::testing
