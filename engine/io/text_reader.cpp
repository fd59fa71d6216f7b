#include "engine/io/text_reader.h"

#include <zlib.h>

#include <filesystem>

#include "engine/core/file_util.h"

namespace locstudio {

Expected<std::unique_ptr<TextReader>> TextReader::Open(const std::string& path, long max_lines) {
  LS_RETURN_IF_ERROR(CheckInputFile(path));
  gzFile gz = gzopen(path.c_str(), "rb");
  if (gz == nullptr) return Unreadable(path + ": cannot open for reading");
  gzbuffer(gz, 1 << 17);
  std::unique_ptr<TextReader> r(new TextReader());
  r->gz_ = gz;
  r->path_ = path;
  r->max_lines_ = max_lines;
  std::error_code ec;
  r->file_size_ = static_cast<long long>(std::filesystem::file_size(path, ec));
  return r;
}

TextReader::~TextReader() {
  if (gz_ != nullptr) gzclose(static_cast<gzFile>(gz_));
}

bool TextReader::NextLine(std::string* line) {
  line->clear();
  if (!status_.ok() || gz_ == nullptr) return false;
  auto* gz = static_cast<gzFile>(gz_);
  char buf[8192];
  bool got_any = false;
  while (gzgets(gz, buf, sizeof(buf)) != nullptr) {
    got_any = true;
    line->append(buf);
    if (!line->empty() && line->back() == '\n') break;
    if (line->size() > kMaxLineBytes) {
      ++line_number_;
      status_ = Error("line longer than " + std::to_string(kMaxLineBytes >> 20) + " MiB");
      return false;
    }
  }
  int err = 0;
  const char* msg = gzerror(gz, &err);
  if (err != Z_OK && err != Z_STREAM_END) {
    ++line_number_;
    status_ = Error(std::string("cannot decompress: ") + (msg != nullptr ? msg : "zlib error") +
                    " (truncated or corrupt gzip file?)");
    return false;
  }
  if (!got_any) return false;
  if (line_number_ >= max_lines_) {
    status_ = Unreadable(path_ + ": larger than " + std::to_string(max_lines_) + " lines");
    return false;
  }
  ++line_number_;
  while (!line->empty() && (line->back() == '\n' || line->back() == '\r')) line->pop_back();
  return true;
}

double TextReader::Fraction() const {
  if (gz_ == nullptr || file_size_ <= 0) return 0.0;
  const double f = static_cast<double>(gzoffset(static_cast<gzFile>(gz_))) / static_cast<double>(file_size_);
  return f > 1.0 ? 1.0 : f;
}

}  // namespace locstudio
