#include "tests/testing/mutations.h"

#include <random>

namespace locstudio::testing {

namespace {

std::vector<std::pair<std::size_t, std::size_t>> NumberSpans(const std::string& s) {
  std::vector<std::pair<std::size_t, std::size_t>> spans;
  std::size_t i = 0;
  while (i < s.size()) {
    const bool starts = (s[i] >= '0' && s[i] <= '9') ||
                        ((s[i] == '-' || s[i] == '.') && i + 1 < s.size() && s[i + 1] >= '0' && s[i + 1] <= '9');
    if (!starts) {
      ++i;
      continue;
    }
    const std::size_t b = i;
    while (i < s.size() && ((s[i] >= '0' && s[i] <= '9') || s[i] == '.' || s[i] == '-' || s[i] == 'e')) ++i;
    spans.emplace_back(b, i - b);
  }
  return spans;
}

std::vector<std::pair<std::size_t, std::size_t>> LineSpans(const std::string& s) {
  std::vector<std::pair<std::size_t, std::size_t>> spans;
  std::size_t b = 0;
  while (b < s.size()) {
    std::size_t e = s.find('\n', b);
    if (e == std::string::npos) e = s.size();
    spans.emplace_back(b, e - b);
    b = e + 1;
  }
  return spans;
}

}  // namespace

std::vector<Mutation> Mutate(const std::string& valid, std::uint64_t seed, int random_variants) {
  std::vector<Mutation> out;
  std::mt19937_64 rng(seed);
  auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };

  out.push_back({"empty file", ""});
  out.push_back({"only a newline", "\n"});
  for (int pct : {1, 13, 37, 50, 71, 99}) {
    out.push_back({"truncated at " + std::to_string(pct) + "%", valid.substr(0, valid.size() * pct / 100)});
  }
  out.push_back({"binary junk line", valid + "\x01\x02\xff\xfe garbage \x7f\n"});
  out.push_back(
      {"NUL byte", valid.substr(0, valid.size() / 2) + std::string(1, '\0') + valid.substr(valid.size() / 2)});
  out.push_back({"very long line", valid + std::string(200000, '9') + "\n"});
  out.push_back({"CRLF line ends", [&] {
                   std::string s;
                   for (char c : valid) {
                     if (c == '\n') s += '\r';
                     s += c;
                   }
                   return s;
                 }()});

  const auto numbers = NumberSpans(valid);
  const auto lines = LineSpans(valid);
  static const char* kBadNumbers[] = {
      "1e308",      "-1e308", "1e999", "nan", "inf",  "-inf", "-1", "0", "99999999999999999999999",
      "4294967297", "x",      "",      "--3", "1.2.3"};
  for (int k = 0; k < random_variants; ++k) {
    std::string s = valid;
    const int kind = static_cast<int>(rng() % 5);
    if (kind == 0 && !numbers.empty()) {
      const auto [b, n] = numbers[pick(numbers.size())];
      const char* bad = kBadNumbers[pick(std::size(kBadNumbers))];
      s.replace(b, n, bad);
      out.push_back({"number at byte " + std::to_string(b) + " -> '" + bad + "'", s});
    } else if (kind == 1 && !s.empty()) {
      const std::size_t at = pick(s.size());
      s[at] = static_cast<char>(rng() % 256);
      out.push_back({"garbled byte " + std::to_string(at), s});
    } else if (kind == 2 && !numbers.empty()) {
      const auto [b, n] = numbers[pick(numbers.size())];
      s.erase(b, n);
      out.push_back({"deleted token at byte " + std::to_string(b), s});
    } else if (kind == 3 && !lines.empty()) {
      const auto [b, n] = lines[pick(lines.size())];
      s.erase(b, n);
      out.push_back({"emptied line at byte " + std::to_string(b), s});
    } else if (!lines.empty()) {
      const auto [b, n] = lines[pick(lines.size())];
      const std::string line = s.substr(b, n);
      s.insert(b, line + " " + line + "\n");
      out.push_back({"doubled line at byte " + std::to_string(b), s});
    }
  }
  return out;
}

}  // namespace locstudio::testing
