#include "app/batch/progress_bar.h"

#include <unistd.h>

#include <cstdio>

namespace locstudio::batch {

ProgressBar::ProgressBar(std::string label) : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) != 0) {}

ProgressFn ProgressBar::Callback() {
  if (!enabled_) return {};
  return [this](double fraction, std::string_view stage) {
    const int percent = static_cast<int>(fraction * 100.0);
    if (percent == last_percent_) return;
    last_percent_ = percent;
    constexpr int kWidth = 40;
    const int filled = percent * kWidth / 100;
    std::fprintf(stderr, "\r%s %-12.*s [%.*s%*s] %3d%%", label_.c_str(), static_cast<int>(stage.size()), stage.data(),
                 filled, "########################################", kWidth - filled, "", percent);
    std::fflush(stderr);
  };
}

void ProgressBar::Finish() {
  if (enabled_ && last_percent_ >= 0) std::fprintf(stderr, "\n");
}

}  // namespace locstudio::batch
