#pragma once
// Strict CSV rows for the dataset readers (native dataset, GT points): one
// line split on commas, typed field access whose errors read
// "FILE:LINE: expected a number for column 'x', got 'abc'", and the shortest
// round-trip number formatting the writers use, so that
// Parse(Format(v)) == v bit for bit.
//
// Fields are trimmed of surrounding spaces. A field that starts with '"' is
// quoted as in RFC 4180 ("" inside stands for one quote), so names may hold
// commas.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/status.h"

namespace locstudio {

// Shortest text that reads back to the same value (std::to_chars); "inf",
// "-inf", "nan" for non-finite values.
std::string FormatShortest(double value);
std::string FormatShortest(float value);

// `text` as one CSV field (RFC 4180, 2.6-2.7): quoted, with inner quotes
// doubled, when it holds a comma, a quote, a line break, surrounding spaces
// (which our reader trims otherwise), or starts with '#' (a comment line
// otherwise).
std::string QuoteCsvField(std::string_view text);

// A value as shown inside an error message: quoted, at most 40 characters,
// control and non-ASCII bytes as '?'.
std::string QuoteForMessage(std::string_view value);

class CsvRow {
 public:
  // More fields than this on one line is an error, not an allocation.
  static constexpr std::size_t kMaxFields = std::size_t{1} << 20;

  // Splits `line`, read from `file` at 1-based `line_number`.
  static Expected<CsvRow> Parse(std::string_view line, const std::string& file, long line_number);

  std::size_t size() const { return fields_.size(); }
  const std::string& field(std::size_t i) const { return fields_[i]; }
  const std::vector<std::string>& fields() const { return fields_; }
  long line() const { return line_; }

  // "file:line: what".
  Status Error(const std::string& what) const;
  // Error unless the row has exactly `count` fields; `layout` names them.
  Status ExpectSize(std::size_t count, const std::string& layout) const;

  // Typed reads of field i; `column` names it in the error.
  Status Read(std::size_t i, std::string_view column, std::int64_t* out) const;
  Status Read(std::size_t i, std::string_view column, int* out) const;
  Status Read(std::size_t i, std::string_view column, double* out) const;  // finite
  Status Read(std::size_t i, std::string_view column, float* out) const;   // finite, in float range
  Status Read(std::size_t i, std::string_view column, bool* out) const;    // 0 or 1
  // A float that may also be inf, -inf or nan (laser ranges).
  Status ReadAnyFloat(std::size_t i, std::string_view column, float* out) const;

 private:
  std::vector<std::string> fields_;
  std::string file_;
  long line_ = 0;
};

}  // namespace locstudio
