#include "engine/io/csv_row.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "engine/core/parse.h"

namespace locstudio {

namespace {

template <typename T>
std::string Shortest(T value) {
  if (std::isnan(value)) return std::signbit(value) ? "-nan" : "nan";
  if (std::isinf(value)) return value < 0 ? "-inf" : "inf";
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), value);
  LS_CHECK(ec == std::errc()) << "to_chars failed";
  return std::string(buf, end);
}

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

}  // namespace

std::string FormatShortest(double value) { return Shortest(value); }
std::string FormatShortest(float value) { return Shortest(value); }

std::string QuoteCsvField(std::string_view text) {
  const bool needs = text.find_first_of(",\"\r\n") != std::string_view::npos ||
                     (!text.empty() && (IsSpace(text.front()) || IsSpace(text.back()) || text.front() == '#'));
  if (!needs) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string QuoteForMessage(std::string_view value) {
  std::string out = "'";
  for (std::size_t i = 0; i < value.size() && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(value[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (value.size() > 40) out += "...";
  return out + "'";
}

Expected<CsvRow> CsvRow::Parse(std::string_view line, const std::string& file, long line_number) {
  CsvRow row;
  row.file_ = file;
  row.line_ = line_number;
  if (static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) >= kMaxFields) {
    return row.Error("expected at most " + std::to_string(kMaxFields) + " fields, got more");
  }
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && IsSpace(line[i])) ++i;
    std::string value;
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            value += '"';
            i += 2;
            continue;
          }
          closed = true;
          ++i;
          break;
        }
        value += line[i++];
      }
      if (!closed) return row.Error("expected a closing '\"' in field " + std::to_string(row.size() + 1));
      while (i < line.size() && IsSpace(line[i])) ++i;
      if (i < line.size() && line[i] != ',') {
        return row.Error("expected ',' after the quoted field " + std::to_string(row.size() + 1) + ", got " +
                         QuoteForMessage(line.substr(i, 1)));
      }
    } else {
      const std::size_t end = std::min(line.find(',', i), line.size());
      value = std::string(TrimWhitespace(line.substr(i, end - i)));
      i = end;
    }
    row.fields_.push_back(std::move(value));
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return row;
}

Status CsvRow::Error(const std::string& what) const { return ParseError(file_, line_, what); }

Status CsvRow::ExpectSize(std::size_t count, const std::string& layout) const {
  if (fields_.size() == count) return Status::Ok();
  return Error("expected " + std::to_string(count) + " fields (" + layout + "), got " + std::to_string(fields_.size()));
}

Status CsvRow::Read(std::size_t i, std::string_view column, std::int64_t* out) const {
  const auto v = i < size() ? ParseInt(fields_[i]) : std::nullopt;
  if (!v) {
    return Error("expected an integer for column '" + std::string(column) + "', got " +
                 (i < size() ? QuoteForMessage(fields_[i]) : std::string("nothing")));
  }
  *out = *v;
  return Status::Ok();
}

Status CsvRow::Read(std::size_t i, std::string_view column, int* out) const {
  std::int64_t v = 0;
  LS_RETURN_IF_ERROR(Read(i, column, &v));
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    return Error("expected a 32-bit integer for column '" + std::string(column) + "', got " +
                 QuoteForMessage(fields_[i]));
  }
  *out = static_cast<int>(v);
  return Status::Ok();
}

Status CsvRow::Read(std::size_t i, std::string_view column, double* out) const {
  const auto v = i < size() ? ParseDouble(fields_[i]) : std::nullopt;
  if (!v) {
    return Error("expected a finite number for column '" + std::string(column) + "', got " +
                 (i < size() ? QuoteForMessage(fields_[i]) : std::string("nothing")));
  }
  *out = *v;
  return Status::Ok();
}

Status CsvRow::Read(std::size_t i, std::string_view column, float* out) const {
  float v = 0.0f;
  LS_RETURN_IF_ERROR(ReadAnyFloat(i, column, &v));
  if (!std::isfinite(v)) {
    return Error("expected a finite number for column '" + std::string(column) + "', got " +
                 QuoteForMessage(fields_[i]));
  }
  *out = v;
  return Status::Ok();
}

Status CsvRow::ReadAnyFloat(std::size_t i, std::string_view column, float* out) const {
  if (i >= size()) return Error("expected a number for column '" + std::string(column) + "', got nothing");
  std::string_view text = fields_[i];
  if (text == "inf" || text == "-inf" || text == "nan" || text == "-nan") {
    const float inf = std::numeric_limits<float>::infinity();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    *out = text == "inf" ? inf : text == "-inf" ? -inf : text == "nan" ? nan : -nan;
    return Status::Ok();
  }
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  float v = 0.0f;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) {
    return Error("expected a number in float range for column '" + std::string(column) + "', got " +
                 QuoteForMessage(fields_[i]));
  }
  *out = v;
  return Status::Ok();
}

Status CsvRow::Read(std::size_t i, std::string_view column, bool* out) const {
  if (i < size() && (fields_[i] == "0" || fields_[i] == "1")) {
    *out = fields_[i] == "1";
    return Status::Ok();
  }
  return Error("expected 0 or 1 for column '" + std::string(column) + "', got " +
               (i < size() ? QuoteForMessage(fields_[i]) : std::string("nothing")));
}

}  // namespace locstudio
