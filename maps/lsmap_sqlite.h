#pragma once
// Internal to maps/lsmap_*.cpp: a thin RAII layer over the SQLite C API.
// Every call's result is checked and turned into a Status naming the file;
// statements are finalized and connections closed by destructors.
//
// Each row of an .lsmap table ends with a `crc` column: the CRC-32 of the
// row's other values in column order (an integer or real as its 8 bytes,
// little-endian; a text or blob as its 8-byte length, then its bytes).
// SQLite checks its own pages, not the bytes a row holds, so this is what
// turns a garbled image or descriptor into an error instead of a map that
// silently differs. Statement accumulates it as values are bound or read.

#include <cstdint>
#include <string>
#include <string_view>

#include "engine/core/status.h"

struct sqlite3;
struct sqlite3_stmt;

namespace locstudio::lsmap {

class Db {
 public:
  enum class Mode { kReadOnly, kCreate };
  // `label` starts every message (the path the caller gave).
  static Expected<Db> Open(const std::string& path, Mode mode, const std::string& label);
  Db(Db&& o) noexcept : db_(o.db_), label_(std::move(o.label_)) { o.db_ = nullptr; }
  Db& operator=(Db&&) = delete;
  Db(const Db&) = delete;
  ~Db();

  // Runs one or more statements without results.
  Status Exec(const char* sql, std::string_view what);
  // "LABEL: WHAT: <SQLite's message>".
  Status Error(std::string_view what) const;
  // Closes now, reporting an error (the destructor would swallow it).
  Status Close();

  sqlite3* get() const { return db_; }
  const std::string& label() const { return label_; }

 private:
  Db(sqlite3* db, std::string label) : db_(db), label_(std::move(label)) {}
  sqlite3* db_ = nullptr;
  std::string label_;
};

class Statement {
 public:
  // `what` names the statement's table in messages ("keyframes").
  static Expected<Statement> Prepare(Db& db, const char* sql, std::string what);
  Statement(Statement&& o) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  ~Statement();

  // Writing: bind the row's values in column order (1-based), then BindCrc
  // with the last parameter's index, then Run.
  Status BindInt(int index, std::int64_t v);
  Status BindDouble(int index, double v);
  Status BindText(int index, std::string_view v);
  Status BindBlob(int index, std::string_view v);
  Status BindCrc(int index);
  // Steps to completion, then resets for the next row.
  Status Run();

  // Reading: Next() is true with a row, false at the end. The getters
  // check the column's type and feed the row's CRC; a mismatch is kept and
  // reported by RowStatus, so reading code is a list of assignments.
  Expected<bool> Next();
  std::int64_t Int(int column);
  double Double(int column);
  std::string Text(int column);
  std::string_view Blob(int column);  // valid until the next Next()
  // OK when every getter of this row found its type and the row's CRC in
  // `crc_column` matches what was read (no CRC check with a negative
  // column: counts and sums); else "LABEL: ROW: ...".
  Status RowStatus(int crc_column, std::string_view row);
  // Only the type checks of RowStatus (so that a reader can check sizes
  // first, which say more than a CRC mismatch).
  Status TypeStatus(std::string_view row) const;

 private:
  Statement(sqlite3_stmt* stmt, const Db* db, std::string what) : stmt_(stmt), db_(db), what_(std::move(what)) {}
  void Feed(const void* data, std::size_t n);
  void FeedLength(std::size_t n);
  bool Expect(int column, int type);
  Status BindError(int index);

  sqlite3_stmt* stmt_ = nullptr;
  const Db* db_ = nullptr;
  std::string what_;
  std::uint32_t crc_ = 0;
  std::string row_error_;
};

}  // namespace locstudio::lsmap
