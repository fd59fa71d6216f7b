#include "maps/lsmap_sqlite.h"

#include <sqlite3.h>
#include <zlib.h>

#include <bit>
#include <cstring>

namespace locstudio::lsmap {

static_assert(std::endian::native == std::endian::little, "the .lsmap blobs and CRCs assume a little-endian host");

namespace {

const char* TypeName(int type) {
  switch (type) {
    case SQLITE_INTEGER: return "INTEGER";
    case SQLITE_FLOAT: return "REAL";
    case SQLITE_TEXT: return "TEXT";
    case SQLITE_BLOB: return "BLOB";
    default: return "NULL";
  }
}

// A non-null pointer for empty values: SQLite binds a null pointer as NULL.
const char kEmpty[1] = {0};

}  // namespace

Expected<Db> Db::Open(const std::string& path, Mode mode, const std::string& label) {
  sqlite3* db = nullptr;
  const int flags = mode == Mode::kReadOnly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    return Unreadable(label + ": cannot open as a SQLite database: " + message);
  }
  sqlite3_extended_result_codes(db, 1);
  return Db(db, label);
}

Db::~Db() { sqlite3_close(db_); }

Status Db::Close() {
  if (db_ == nullptr) return Status::Ok();
  const int rc = sqlite3_close(db_);
  if (rc != SQLITE_OK) return Error("closing");  // statements still open: a bug, reported
  db_ = nullptr;
  return Status::Ok();
}

Status Db::Error(std::string_view what) const {
  const int code = sqlite3_errcode(db_);
  const std::string message = label_ + ": " + std::string(what) + ": " + sqlite3_errmsg(db_);
  const int primary = code & 0xff;
  if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB || primary == SQLITE_FORMAT) {
    return {StatusCode::kParseError, message};
  }
  if (primary == SQLITE_FULL || primary == SQLITE_IOERR || primary == SQLITE_READONLY) return IoError(message);
  return {StatusCode::kInternal, message};
}

Status Db::Exec(const char* sql, std::string_view what) {
  if (sqlite3_exec(db_, sql, nullptr, nullptr, nullptr) != SQLITE_OK) return Error(what);
  return Status::Ok();
}

Expected<Statement> Statement::Prepare(Db& db, const char* sql, std::string what) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db.get(), sql, -1, &stmt, nullptr) != SQLITE_OK) {
    sqlite3_finalize(stmt);
    return db.Error(what);
  }
  return Statement(stmt, &db, std::move(what));
}

Statement::Statement(Statement&& o) noexcept
    : stmt_(o.stmt_), db_(o.db_), what_(std::move(o.what_)), crc_(o.crc_), row_error_(std::move(o.row_error_)) {
  o.stmt_ = nullptr;
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::Feed(const void* data, std::size_t n) {
  if (n == 0) return;  // crc32_z of a null pointer is its initial value, not a no-op
  crc_ = static_cast<std::uint32_t>(crc32_z(crc_, static_cast<const Bytef*>(data), n));
}

void Statement::FeedLength(std::size_t n) {
  const std::uint64_t v = n;
  Feed(&v, sizeof v);
}

Status Statement::BindError(int index) { return db_->Error(what_ + ": binding value " + std::to_string(index)); }

Status Statement::BindInt(int index, std::int64_t v) {
  if (sqlite3_bind_int64(stmt_, index, v) != SQLITE_OK) return BindError(index);
  Feed(&v, sizeof v);
  return Status::Ok();
}

Status Statement::BindDouble(int index, double v) {
  if (v == 0.0) v = 0.0;  // SQLite keeps a REAL -0.0 as 0.0: the CRC covers the value read back
  if (sqlite3_bind_double(stmt_, index, v) != SQLITE_OK) return BindError(index);
  Feed(&v, sizeof v);
  return Status::Ok();
}

Status Statement::BindText(int index, std::string_view v) {
  if (sqlite3_bind_text64(stmt_, index, v.empty() ? kEmpty : v.data(), v.size(), SQLITE_STATIC, SQLITE_UTF8) !=
      SQLITE_OK) {
    return BindError(index);
  }
  FeedLength(v.size());
  Feed(v.data(), v.size());
  return Status::Ok();
}

Status Statement::BindBlob(int index, std::string_view v) {
  if (sqlite3_bind_blob64(stmt_, index, v.empty() ? kEmpty : v.data(), v.size(), SQLITE_STATIC) != SQLITE_OK) {
    return BindError(index);
  }
  FeedLength(v.size());
  Feed(v.data(), v.size());
  return Status::Ok();
}

Status Statement::BindCrc(int index) {
  if (sqlite3_bind_int64(stmt_, index, crc_) != SQLITE_OK) return BindError(index);
  return Status::Ok();
}

Status Statement::Run() {
  const int rc = sqlite3_step(stmt_);
  crc_ = 0;
  if (rc != SQLITE_DONE) {
    Status status = db_->Error("writing " + what_);
    sqlite3_reset(stmt_);
    return status;
  }
  // Bound text and blobs are SQLITE_STATIC: drop them before the caller's buffers go.
  if (sqlite3_reset(stmt_) != SQLITE_OK || sqlite3_clear_bindings(stmt_) != SQLITE_OK) {
    return db_->Error("writing " + what_);
  }
  return Status::Ok();
}

Expected<bool> Statement::Next() {
  crc_ = 0;
  row_error_.clear();
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return db_->Error("reading " + what_);
}

bool Statement::Expect(int column, int type) {
  const int actual = sqlite3_column_type(stmt_, column);
  if (actual == type) return true;
  if (row_error_.empty()) {
    row_error_ = std::string("column ") + sqlite3_column_name(stmt_, column) + " holds " + TypeName(actual) +
                 ", expected " + TypeName(type);
  }
  return false;
}

std::int64_t Statement::Int(int column) {
  const std::int64_t v = Expect(column, SQLITE_INTEGER) ? sqlite3_column_int64(stmt_, column) : 0;
  Feed(&v, sizeof v);
  return v;
}

double Statement::Double(int column) {
  const double v = Expect(column, SQLITE_FLOAT) ? sqlite3_column_double(stmt_, column) : 0.0;
  Feed(&v, sizeof v);
  return v;
}

std::string Statement::Text(int column) {
  std::string v;
  if (Expect(column, SQLITE_TEXT)) {
    const auto* p = sqlite3_column_text(stmt_, column);
    v.assign(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
  }
  FeedLength(v.size());
  Feed(v.data(), v.size());
  return v;
}

std::string_view Statement::Blob(int column) {
  std::string_view v;
  if (Expect(column, SQLITE_BLOB)) {
    const void* p = sqlite3_column_blob(stmt_, column);
    const int n = sqlite3_column_bytes(stmt_, column);
    if (p != nullptr && n > 0) v = std::string_view(static_cast<const char*>(p), static_cast<std::size_t>(n));
  }
  FeedLength(v.size());
  Feed(v.data(), v.size());
  return v;
}

Status Statement::TypeStatus(std::string_view row) const {
  if (row_error_.empty()) return Status::Ok();
  return ParseError(db_->label(), 0, std::string(row) + ": " + row_error_);
}

Status Statement::RowStatus(int crc_column, std::string_view row) {
  const std::uint32_t computed = crc_;
  if (row_error_.empty() && crc_column >= 0 && Expect(crc_column, SQLITE_INTEGER)) {
    const std::int64_t stored = sqlite3_column_int64(stmt_, crc_column);
    if (stored != static_cast<std::int64_t>(computed)) {
      row_error_ = "checksum mismatch (stored " + std::to_string(stored) + ", computed " + std::to_string(computed) +
                   "): the file is damaged";
    }
  }
  if (row_error_.empty()) return Status::Ok();
  return ParseError(db_->label(), 0, std::string(row) + ": " + row_error_);
}

}  // namespace locstudio::lsmap
