// SHA-256 (FIPS 180-4) through nettle's implementation.

#include "engine/core/sha256.h"

#include <nettle/sha2.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

namespace locstudio {

namespace {

class Sha256 {
 public:
  Sha256() { sha256_init(&ctx_); }

  void Update(std::string_view data) {
    sha256_update(&ctx_, data.size(), reinterpret_cast<const std::uint8_t*>(data.data()));
  }

  std::string HexDigest() {
    std::uint8_t digest[SHA256_DIGEST_SIZE];
    sha256_digest(&ctx_, SHA256_DIGEST_SIZE, digest);  // also resets the context
    static const char* kHex = "0123456789abcdef";
    std::string hex;
    hex.reserve(2 * SHA256_DIGEST_SIZE);
    for (const std::uint8_t b : digest) {
      hex += kHex[b >> 4];
      hex += kHex[b & 15];
    }
    return hex;
  }

 private:
  sha256_ctx ctx_;
};

Expected<std::string> HashFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound(path + ": cannot open for hashing");
  Sha256 sha;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    sha.Update(std::string_view(buf.data(), static_cast<std::size_t>(in.gcount())));
  }
  if (in.bad()) return Unreadable(path + ": read error while hashing");
  return sha.HexDigest();
}

}  // namespace

std::string Sha256Hex(std::string_view bytes) {
  Sha256 sha;
  sha.Update(bytes);
  return sha.HexDigest();
}

Expected<std::string> Sha256OfPath(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return HashFile(path);
  std::vector<std::string> files;
  for (auto it = fs::recursive_directory_iterator(path, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it->is_regular_file(ec)) files.push_back(fs::relative(it->path(), path, ec).generic_string());
  }
  if (ec) return Unreadable(path + ": cannot list for hashing: " + ec.message());
  std::sort(files.begin(), files.end());
  Sha256 sha;
  for (const auto& f : files) {
    LS_ASSIGN_OR_RETURN(const std::string h, HashFile((fs::path(path) / f).string()));
    sha.Update(f);
    sha.Update(std::string_view("\0", 1));
    sha.Update(h + "\n");
  }
  return sha.HexDigest();
}

}  // namespace locstudio
