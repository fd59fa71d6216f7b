#include "maps/lsmap_open.h"

#include <sys/stat.h>

#include <cstring>
#include <fstream>
#include <map>

#include "engine/core/file_util.h"
#include "maps/lsmap_file.h"
#include "maps/lsmap_schema.h"

namespace locstudio::lsmap {

namespace {

// The 100-byte database header (sqlite.org/fileformat.html, section 1.3).
constexpr std::size_t kHeaderBytes = 100;
constexpr char kMagic[] = "SQLite format 3";  // with its terminating zero: 16 bytes

std::uint32_t Be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

Status NotAMap(const std::string& path, const std::string& why) {
  return ParseError(path, 0, "not a locstudio map (.lsmap): " + why);
}

Status CheckHeader(const std::string& path) {
  LS_RETURN_IF_ERROR(CheckInputFile(path));
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return Unreadable(path + ": cannot read its size");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size == 0) return NotAMap(path, "the file is empty");
  unsigned char h[kHeaderBytes] = {};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(h), kHeaderBytes);
  if (static_cast<std::size_t>(in.gcount()) < sizeof kMagic || std::memcmp(h, kMagic, sizeof kMagic) != 0) {
    return NotAMap(path, "not a SQLite database");
  }
  if (size < kHeaderBytes) return ParseError(path, 0, "truncated: " + std::to_string(size) + " bytes");
  const std::uint32_t raw_page = (std::uint32_t{h[16]} << 8) | h[17];
  const std::uint32_t page_size = raw_page == 1 ? 65536 : raw_page;
  if (page_size < 512 || (page_size & (page_size - 1)) != 0) {
    return ParseError(path, 0, "damaged header: page size " + std::to_string(raw_page));
  }
  if (Be32(h + 68) != kLsmapApplicationId) return NotAMap(path, "a SQLite database of another application");
  // The page count is valid when the change counter equals version-valid-for.
  const std::uint64_t pages = Be32(h + 28);
  if (Be32(h + 24) == Be32(h + 92) && size < pages * page_size) {
    return ParseError(
        path, 0, "truncated: " + std::to_string(size) + " bytes, its header says " + std::to_string(pages * page_size));
  }
  if (size % page_size != 0) {
    return ParseError(path, 0, "truncated: " + std::to_string(size) + " bytes is not a whole number of pages");
  }
  return Status::Ok();
}

Status CheckPages(Db& db) {
  LS_ASSIGN_OR_RETURN(Statement q, Statement::Prepare(db, "PRAGMA quick_check(1)", "checking pages"));
  LS_ASSIGN_OR_RETURN(const bool row, q.Next());
  if (!row) return ParseError(db.label(), 0, "quick_check returned nothing");
  const std::string result = q.Text(0);
  if (result != "ok") return ParseError(db.label(), 0, "damaged: " + result);
  return Status::Ok();
}

Status CheckTables(Db& db) {
  LS_ASSIGN_OR_RETURN(Statement q,
                      Statement::Prepare(db, "SELECT name FROM sqlite_schema WHERE type = 'table'", "schema"));
  std::map<std::string, bool> present;
  for (;;) {
    LS_ASSIGN_OR_RETURN(const bool row, q.Next());
    if (!row) break;
    present[q.Text(0)] = true;
  }
  for (const char* table : kTables) {
    if (!present.count(table)) return NotAMap(db.label(), std::string("no table '") + table + "'");
  }
  return Status::Ok();
}

Status ReadMeta(Db& db, Meta* meta) {
  LS_ASSIGN_OR_RETURN(Statement q, Statement::Prepare(db, "SELECT key, value, crc FROM meta", "meta"));
  std::map<std::string, std::string> values;
  for (;;) {
    LS_ASSIGN_OR_RETURN(const bool row, q.Next());
    if (!row) break;
    std::string key = q.Text(0);
    std::string value = q.Text(1);
    LS_RETURN_IF_ERROR(q.RowStatus(2, "meta " + key));
    values[key] = value;
  }
  if (values["format"] != kFormatName) return NotAMap(db.label(), "meta has no format 'locstudio-map'");
  const std::string& v = values["schema_version"];
  if (v.empty() || v.size() > 9 || v.find_first_not_of("0123456789") != std::string::npos) {
    return ParseError(db.label(), 0, "meta: schema_version '" + v + "' is not a version number");
  }
  meta->schema_version = std::stoi(v);
  const std::string ours = std::to_string(kLsmapSchemaVersion);
  if (meta->schema_version > kLsmapSchemaVersion) {
    return Unsupported(db.label() + ": schema_version " + v + " is newer than this program reads (" + ours +
                       "); a newer locstudio wrote it");
  }
  if (meta->schema_version != kLsmapSchemaVersion) {
    return Unsupported(db.label() + ": schema_version " + v + " is not one this program reads (" + ours + ")");
  }
  meta->writer_version = values["writer_version"];
  meta->created_utc = values["created_utc"];
  return Status::Ok();
}

}  // namespace

Expected<Db> OpenForReading(const std::string& path, bool check_pages, Meta* meta) {
  LS_RETURN_IF_ERROR(CheckHeader(path));
  LS_ASSIGN_OR_RETURN(Db db, Db::Open(path, Db::Mode::kReadOnly, path));
  if (check_pages) LS_RETURN_IF_ERROR(CheckPages(db));
  LS_RETURN_IF_ERROR(CheckTables(db));
  LS_RETURN_IF_ERROR(ReadMeta(db, meta));
  return db;
}

}  // namespace locstudio::lsmap
