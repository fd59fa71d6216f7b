#pragma once
// Internal to maps/lsmap_read.cpp: opening an .lsmap file for reading, with
// every check that comes before its rows (maps/lsmap_file.h lists them).

#include <string>

#include "engine/core/status.h"
#include "maps/lsmap_sqlite.h"

namespace locstudio::lsmap {

struct Meta {
  int schema_version = 0;
  std::string writer_version;
  std::string created_utc;
};

// 1. a regular, non-empty file whose header is a SQLite database's with
//    the .lsmap application_id and no fewer bytes than its page count says;
// 2. opened read-only; with `check_pages`, PRAGMA quick_check of every page;
// 3. every table of the schema present; meta rows intact, the format
//    "locstudio-map" and the schema_version one this program reads.
Expected<Db> OpenForReading(const std::string& path, bool check_pages, Meta* meta);

}  // namespace locstudio::lsmap
