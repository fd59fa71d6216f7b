#pragma once
// Fuzz-style variants of a valid text file, for reader robustness tests:
// every reader must turn each of them into either a value or an error that
// names the file (and the line where there is one), never a crash.

#include <cstdint>
#include <string>
#include <vector>

namespace locstudio::testing {

struct Mutation {
  std::string name;  // "truncated at 37%", "garbled byte 120", ...
  std::string text;
};

// Deterministic for a given seed: truncations (mid-line, mid-number, empty),
// garbled bytes, numbers replaced by huge values / nan / inf / -1 / text,
// deleted and duplicated tokens and lines, a line of binary junk, a very
// long line, and a line with a NUL byte.
std::vector<Mutation> Mutate(const std::string& valid, std::uint64_t seed, int random_variants = 40);

}  // namespace locstudio::testing
