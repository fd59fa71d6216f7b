#pragma once
// A run's relocalization attempts (engine/reloc/reloc_attempt.h) as JSON:
// runs/<name>/relocalizations.json beside the stored run (run_store.h), so
// a reused run's report still explains them. Every field of RelocAttempt is
// kept; poses are [x, y, yaw] (m, rad). Layout in docs/formats.md.

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/reloc/reloc_attempt.h"

namespace locstudio {

std::string RelocAttemptsJson(const std::vector<RelocAttempt>& attempts);
// `file` names the source in error messages.
Expected<std::vector<RelocAttempt>> ParseRelocAttemptsJson(const std::string& text, const std::string& file);

}  // namespace locstudio
