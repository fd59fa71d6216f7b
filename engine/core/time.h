#pragma once
// Time in locstudio: every stamp is an int64 count of nanoseconds
// (`Timestamp`), on whatever epoch the source log uses. Durations are int64
// nanoseconds too. Conversions to seconds exist only at the boundaries
// (file formats, tables, UI).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace locstudio {

using Timestamp = std::int64_t;  // nanoseconds
using Duration = std::int64_t;   // nanoseconds

constexpr Duration kNanosPerSecond = 1'000'000'000;

// Rounds to the nearest nanosecond.
Timestamp SecondsToStamp(double seconds);
double StampToSeconds(Timestamp stamp);

// Parses a decimal number of seconds ("1305031098.6659", "-0.5", "12")
// exactly, without going through a double, so stamps with 16 significant
// digits keep all of them. Accepts an exponent ("1.2e3") through a double
// fallback. Returns nullopt on anything that is not a finite number within
// the int64 nanosecond range.
std::optional<Timestamp> ParseSeconds(std::string_view text);

// Formats a stamp as seconds with `decimals` fractional digits, exactly
// (no double rounding): FormatSeconds(1305031098665900000, 4) ==
// "1305031098.6659".
std::string FormatSeconds(Timestamp stamp, int decimals = 6);

}  // namespace locstudio
