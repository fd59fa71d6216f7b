#pragma once
// A progress bar on stderr when it is a terminal; silent otherwise (logs,
// CI), so scripted output stays clean.

#include <string>

#include "engine/core/progress.h"

namespace locstudio::batch {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ProgressFn Callback();
  void Finish();

 private:
  std::string label_;
  bool enabled_ = false;
  int last_percent_ = -1;
};

}  // namespace locstudio::batch
