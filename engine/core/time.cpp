#include "engine/core/time.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace locstudio {

Timestamp SecondsToStamp(double seconds) { return static_cast<Timestamp>(std::llround(seconds * 1e9)); }

double StampToSeconds(Timestamp stamp) {
  const Timestamp whole = stamp / kNanosPerSecond;
  const Timestamp frac = stamp % kNanosPerSecond;
  return static_cast<double>(whole) + static_cast<double>(frac) * 1e-9;
}

std::optional<Timestamp> ParseSeconds(std::string_view text) {
  if (text.empty() || text.size() > 64) return std::nullopt;
  std::size_t i = 0;
  bool negative = false;
  if (text[i] == '+' || text[i] == '-') {
    negative = text[i] == '-';
    ++i;
  }
  constexpr Timestamp kMaxWhole = std::numeric_limits<Timestamp>::max() / kNanosPerSecond - 1;
  Timestamp whole = 0;
  std::size_t digits = 0;
  while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
    whole = whole * 10 + (text[i] - '0');
    if (whole > kMaxWhole) return std::nullopt;
    ++i;
    ++digits;
  }
  Timestamp frac = 0;
  Timestamp scale = kNanosPerSecond / 10;
  bool round_up = false;
  if (i < text.size() && text[i] == '.') {
    ++i;
    bool first_dropped = true;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
      if (scale > 0) {
        frac += (text[i] - '0') * scale;
        scale /= 10;
      } else if (first_dropped) {
        round_up = text[i] >= '5';
        first_dropped = false;
      }
      ++i;
      ++digits;
    }
  }
  if (digits == 0) return std::nullopt;
  if (i != text.size()) {
    if (text[i] != 'e' && text[i] != 'E') return std::nullopt;
    // Exponent form: rare in logs; go through a double.
    const std::string copy(text);
    char* end = nullptr;
    const double value = std::strtod(copy.c_str(), &end);
    if (end != copy.c_str() + copy.size() || !std::isfinite(value) ||
        std::abs(value) > static_cast<double>(kMaxWhole)) {
      return std::nullopt;
    }
    return SecondsToStamp(value);
  }
  Timestamp stamp = whole * kNanosPerSecond + frac + (round_up ? 1 : 0);
  return negative ? -stamp : stamp;
}

std::string FormatSeconds(Timestamp stamp, int decimals) {
  if (decimals < 0) decimals = 0;
  if (decimals > 9) decimals = 9;
  std::string sign;
  if (stamp < 0) {
    sign = "-";
    stamp = -stamp;
  }
  Timestamp divisor = 1;
  for (int k = 0; k < 9 - decimals; ++k) divisor *= 10;
  const Timestamp rounded = (stamp + divisor / 2) / divisor;  // in units of 10^-decimals s
  Timestamp unit = 1;
  for (int k = 0; k < decimals; ++k) unit *= 10;
  std::string out = sign + std::to_string(rounded / unit);
  if (decimals > 0) {
    std::string frac = std::to_string(rounded % unit);
    out += '.';
    out += std::string(static_cast<std::size_t>(decimals) - frac.size(), '0') + frac;
  }
  return out;
}

}  // namespace locstudio
