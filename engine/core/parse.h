#pragma once
// Strict number parsing and tokenizing for the text formats. Every parser in
// engine/io goes through these, so "1.5x", "nan", "", "1e999" are rejected the
// same way everywhere.

#include <optional>
#include <string_view>
#include <vector>

namespace locstudio {

// Whole token must be a finite number.
std::optional<double> ParseDouble(std::string_view token);
// Whole token must be an integer that fits.
std::optional<long long> ParseInt(std::string_view token);

// Splits on runs of spaces, tabs and \r (no empty tokens).
std::vector<std::string_view> SplitWhitespace(std::string_view line);
// Splits on one delimiter character, keeping empty fields, trimming spaces.
std::vector<std::string_view> SplitFields(std::string_view line, char delimiter);

std::string_view TrimWhitespace(std::string_view s);

}  // namespace locstudio
