#pragma once
// Reading a log event by event: SensorStream hands out a log's events in log
// order (as SensorLog holds them) without holding the log, so a consumer
// that goes through it once (a localization run, the lost-track check,
// mapping, reading ground truth) needs memory for one event, not for the
// whole log. LogSource opens streams over the same log as often as a
// consumer needs passes: over a log held in memory (the studio, simulated
// inputs) or over a file read from disk as it goes (engine/io's
// OpenLogSource: the native dataset streams its CSV files; formats whose
// reader needs the whole file first are loaded once and held).
//
//   LS_ASSIGN_OR_RETURN(auto stream, source->Open());
//   while (const SensorEvent* e = stream->Next()) Consume(*e);
//   LS_RETURN_IF_ERROR(stream->status());  // a malformed row names FILE:LINE

#include <memory>

#include "engine/core/status.h"
#include "engine/sensors/sensor_log.h"

namespace locstudio {

class SensorStream {
 public:
  virtual ~SensorStream() = default;
  virtual const SensorLogInfo& info() const = 0;
  // The next event in log order, valid until the following call; null at
  // the end of the log or on an error (then status() is not OK).
  virtual const SensorEvent* Next() = 0;
  virtual const Status& status() const = 0;
  // Share of the log read so far, 0..1, for progress bars.
  virtual double Fraction() const = 0;
};

// A stream over `log`, which must outlive it (no event is copied).
std::unique_ptr<SensorStream> StreamOf(const SensorLog& log);

class LogSource {
 public:
  virtual ~LogSource() = default;
  // A new stream from the log's first event.
  virtual Expected<std::unique_ptr<SensorStream>> Open() const = 0;
  virtual const SensorLogInfo& info() const = 0;
  // The whole log when it is held in memory; null when it is streamed.
  virtual const SensorLog* InMemory() const { return nullptr; }
};

// A source over a log held in memory (shared with the caller).
std::shared_ptr<const LogSource> InMemoryLogSource(std::shared_ptr<const SensorLog> log);

// Calls fn(const T&) for every event of type T the stream gives, then
// returns the stream's status.
template <typename T, typename Fn>
Status ForEachEvent(SensorStream& stream, Fn&& fn) {
  while (const SensorEvent* e = stream.Next()) {
    if (const T* p = std::get_if<T>(e)) fn(*p);
  }
  return stream.status();
}

}  // namespace locstudio
