#include "engine/sensors/sensor_stream.h"

namespace locstudio {

namespace {

class LogStream final : public SensorStream {
 public:
  explicit LogStream(const SensorLog& log) : log_(log) {}
  const SensorLogInfo& info() const override { return log_; }
  const SensorEvent* Next() override { return next_ < log_.size() ? &log_[next_++] : nullptr; }
  const Status& status() const override { return status_; }
  double Fraction() const override {
    return log_.empty() ? 1.0 : static_cast<double>(next_) / static_cast<double>(log_.size());
  }

 private:
  const SensorLog& log_;
  std::size_t next_ = 0;
  Status status_;
};

class MemorySource final : public LogSource {
 public:
  explicit MemorySource(std::shared_ptr<const SensorLog> log) : log_(std::move(log)) {}
  Expected<std::unique_ptr<SensorStream>> Open() const override { return StreamOf(*log_); }
  const SensorLogInfo& info() const override { return *log_; }
  const SensorLog* InMemory() const override { return log_.get(); }

 private:
  std::shared_ptr<const SensorLog> log_;
};

}  // namespace

std::unique_ptr<SensorStream> StreamOf(const SensorLog& log) { return std::make_unique<LogStream>(log); }

std::shared_ptr<const LogSource> InMemoryLogSource(std::shared_ptr<const SensorLog> log) {
  return std::make_shared<MemorySource>(std::move(log));
}

}  // namespace locstudio
