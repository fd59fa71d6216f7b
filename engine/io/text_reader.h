#pragma once
// Line-by-line reading of text files, gzip-compressed or not (detected from
// the content, not the name), with the line number kept for error messages.

#include <limits>
#include <memory>
#include <string>

#include "engine/core/status.h"

namespace locstudio {

class TextReader {
 public:
  // Opens `path`; an error names the file. More than `max_lines` lines is an
  // error (readers that stream, holding one line at a time, pass kNoLineLimit).
  static Expected<std::unique_ptr<TextReader>> Open(const std::string& path, long max_lines = kMaxLines);
  ~TextReader();
  TextReader(const TextReader&) = delete;
  TextReader& operator=(const TextReader&) = delete;

  // Reads the next line without its '\n' (and '\r'). Returns false at end of
  // file or on a read error (then status() says which). Lines longer than
  // kMaxLineBytes, and more than kMaxLines lines (a small .gz can expand to
  // gigabytes), are an error, not a memory blow-up.
  bool NextLine(std::string* line);
  long line_number() const { return line_number_; }  // 1-based, of the last line read
  const std::string& path() const { return path_; }
  const Status& status() const { return status_; }
  // Fraction of the (compressed) file consumed, for progress bars.
  double Fraction() const;
  // A parse error at the current line.
  Status Error(const std::string& what) const { return ParseError(path_, line_number_, what); }

  static constexpr std::size_t kMaxLineBytes = 64u << 20;
  // For readers that hold the whole file: seven times the lines of a
  // one-hour simulated dataset's largest file (imu.csv at 200 Hz).
  static constexpr long kMaxLines = 5'000'000;
  static constexpr long kNoLineLimit = std::numeric_limits<long>::max();

 private:
  TextReader() = default;
  void* gz_ = nullptr;  // gzFile; zlib reads plain files transparently
  std::string path_;
  long line_number_ = 0;
  long max_lines_ = kMaxLines;
  long long file_size_ = 0;
  Status status_;
};

}  // namespace locstudio
