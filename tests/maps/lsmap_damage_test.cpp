// Damaged and foreign files: each read is an error whose message names the
// file, or (a byte SQLite never reads) the map intact; never a crash and
// never a map that silently differs. Run under LOCSTUDIO_SANITIZE=ON too.

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>

#include "engine/core/file_util.h"
#include "engine/core/rng.h"
#include "maps/lsmap_file.h"
#include "tests/maps/lsmap_test_maps.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

class LsmapDamage : public ::testing::Test {
 protected:
  void SetUp() override {
    map_ = testing::SyntheticHybridMap(5, 12, 64);  // images fill most pages
    ASSERT_TRUE(WriteLsmap(valid_path(), map_).ok());
    bytes_ = ReadFileToString(valid_path()).value();
  }
  std::string valid_path() const { return dir_.File("valid.lsmap"); }
  std::string Damaged(const std::string& content) const {
    const std::string path = dir_.File("map.lsmap");
    testing::WriteText(path, content);
    return path;
  }
  // Runs one SQL statement on a copy of the valid file, as another program would.
  std::string Edited(const std::string& sql) const {
    const std::string path = Damaged(bytes_);
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    char* error = nullptr;
    EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK) << (error ? error : "");
    sqlite3_free(error);
    sqlite3_close(db);
    return path;
  }
  // The error of both readers (ReadLsmapInfo skips the page check, so it
  // may accept a file whose damage is in a keyframe row).
  static std::string ReadError(const std::string& path) {
    const Expected<HybridMap> read = ReadLsmap(path);
    EXPECT_FALSE(read.ok()) << path;
    if (read.ok()) return "";
    EXPECT_EQ(read.status().message().rfind(path, 0), 0u) << read.status().message();
    return read.status().message();
  }

  testing::TempDir dir_;
  HybridMap map_;
  std::string bytes_;
};

TEST_F(LsmapDamage, AMissingFileIsNotFound) {
  const std::string path = dir_.File("absent.lsmap");
  EXPECT_EQ(ReadLsmap(path).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(ReadLsmapInfo(path).status().code(), StatusCode::kNotFound);
  EXPECT_NE(ReadError(path).find("absent.lsmap"), std::string::npos);
}

TEST_F(LsmapDamage, AnEmptyFileOrPlainTextIsNotAMap) {
  EXPECT_NE(ReadError(Damaged("")).find("the file is empty"), std::string::npos);
  EXPECT_NE(ReadError(Damaged("image: map.pgm\nresolution: 0.05\n")).find("not a SQLite database"), std::string::npos);
  EXPECT_FALSE(ReadLsmapInfo(Damaged("image: map.pgm\n")).ok());
}

TEST_F(LsmapDamage, ADirectoryIsRefused) {
  std::filesystem::create_directory(dir_.File("folder.lsmap"));
  EXPECT_EQ(ReadLsmap(dir_.File("folder.lsmap")).status().code(), StatusCode::kUnreadable);
}

TEST_F(LsmapDamage, ASqliteFileOfAnotherApplicationIsNotAMap) {
  const std::string path = dir_.File("other.db");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE t (x INTEGER); INSERT INTO t VALUES (1);", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  EXPECT_NE(ReadError(path).find("another application"), std::string::npos);
}

TEST_F(LsmapDamage, TruncatedAtTwentyLengthsIsAnError) {
  for (int i = 0; i < 20; ++i) {
    const std::size_t length = i == 0 ? 50 : bytes_.size() * static_cast<std::size_t>(i) / 20;
    const std::string path = Damaged(bytes_.substr(0, length));
    EXPECT_NE(ReadError(path).find("truncated"), std::string::npos) << "length " << length;
    EXPECT_FALSE(ReadLsmapInfo(path).ok()) << "length " << length;
  }
}

// 50 trials, each with one random byte of the file changed (a seeded Rng):
// an error naming the file, or the map intact when SQLite never reads the
// byte (the unused tail of a page, the header's change counter).
TEST_F(LsmapDamage, AFlippedByteIsAnErrorOrChangesNothing) {
  Rng rng(20261224);
  int errors = 0;
  for (int trial = 0; trial < 50; ++trial) {
    std::string garbled = bytes_;
    const auto at = static_cast<std::size_t>(rng.UniformInt(0, static_cast<std::int64_t>(garbled.size()) - 1));
    garbled[at] = static_cast<char>(garbled[at] ^ static_cast<char>(rng.UniformInt(1, 255)));
    const std::string path = Damaged(garbled);
    const Expected<HybridMap> read = ReadLsmap(path);
    if (read.ok()) {
      EXPECT_TRUE(testing::SameMap(map_, *read)) << "byte " << at << " changed the map without an error";
    } else {
      ++errors;
      EXPECT_EQ(read.status().message().rfind(path, 0), 0u) << read.status().message();
    }
    (void)ReadLsmapInfo(path);  // must not crash either
  }
  // Not vacuous: about half the file is bytes a read uses (the rest is the
  // unused tail of 16 KiB pages); 28 of these 50 are errors.
  EXPECT_GE(errors, 15);
}

TEST_F(LsmapDamage, FiftyFlippedBytesAtOnceAreAnError) {
  Rng rng(77);
  std::string garbled = bytes_;
  for (int i = 0; i < 50; ++i) {
    const auto at = static_cast<std::size_t>(rng.UniformInt(100, static_cast<std::int64_t>(garbled.size()) - 1));
    garbled[at] = static_cast<char>(~garbled[at]);
  }
  ReadError(Damaged(garbled));
}

TEST_F(LsmapDamage, AChangedImageByteIsACrcError) {
  const std::string path =
      Edited("UPDATE keyframes SET rgb_png = CAST(replace(rgb_png, X'49444154', X'49444155') AS BLOB) WHERE id = 103");
  EXPECT_NE(ReadError(path).find("keyframe 103: checksum mismatch"), std::string::npos);
  // ReadLsmapInfo reads no image bytes, so it still gives the counts.
  const Expected<LsmapInfo> info = ReadLsmapInfo(path);
  ASSERT_TRUE(info.ok()) << info.status().ToString();
  EXPECT_EQ(info->keyframes, map_.keyframes.size());
}

TEST_F(LsmapDamage, ABlobOfTheWrongSizeNamesTheRowAndTheSizes) {
  EXPECT_NE(ReadError(Edited("UPDATE keyframes SET gist = zeroblob(100) WHERE id = 112"))
                .find("keyframe 112: gist blob is 100 bytes, expected 3840"),
            std::string::npos);
  EXPECT_NE(ReadError(Edited("UPDATE grids SET cells = zeroblob(7) WHERE name = 'cost'"))
                .find("grid 'cost': cells blob is 7 bytes, expected 120 x 80 = 9600"),
            std::string::npos);
  EXPECT_NE(ReadError(Edited("UPDATE keyframes SET keypoint_count = keypoint_count + 1 WHERE id = 100"))
                .find("keyframe 100: keypoints blob is"),
            std::string::npos);
  EXPECT_NE(ReadError(Edited("UPDATE keyframes SET width = 'wide' WHERE id = 100"))
                .find("keyframe 100: column width holds TEXT, expected INTEGER"),
            std::string::npos);
}

TEST_F(LsmapDamage, AMissingTableIsNamed) {
  EXPECT_NE(ReadError(Edited("DROP TABLE octomap")).find("no table 'octomap'"), std::string::npos);
  EXPECT_FALSE(ReadLsmapInfo(Edited("DROP TABLE keyframes")).ok());
}

// The meta row as another writer would make it, with its CRC (maps/lsmap_sqlite.h).
std::string MetaRow(const std::string& key, const std::string& value) {
  std::uint32_t crc = 0;
  for (const std::string& s : {key, value}) {
    const std::uint64_t n = s.size();
    crc = static_cast<std::uint32_t>(crc32_z(crc, reinterpret_cast<const Bytef*>(&n), sizeof n));
    crc = static_cast<std::uint32_t>(crc32_z(crc, reinterpret_cast<const Bytef*>(s.data()), s.size()));
  }
  return "UPDATE meta SET value = '" + value + "', crc = " + std::to_string(crc) + " WHERE key = '" + key + "'";
}

TEST_F(LsmapDamage, ANewerOrUnknownSchemaVersionIsUnsupported) {
  const std::string newer = Edited(MetaRow("schema_version", "2"));
  EXPECT_EQ(ReadLsmap(newer).status().code(), StatusCode::kUnsupported);
  EXPECT_NE(ReadError(newer).find("schema_version 2 is newer than this program reads (1)"), std::string::npos);
  EXPECT_EQ(ReadLsmapInfo(newer).status().code(), StatusCode::kUnsupported);
  EXPECT_NE(ReadError(Edited(MetaRow("schema_version", "0"))).find("schema_version 0 is not one"), std::string::npos);
  EXPECT_NE(ReadError(Edited(MetaRow("schema_version", "one"))).find("is not a version number"), std::string::npos);
  // Without its CRC updated, the edit is damage.
  EXPECT_NE(ReadError(Edited("UPDATE meta SET value = '2' WHERE key = 'schema_version'")).find("checksum mismatch"),
            std::string::npos);
}

}  // namespace
}  // namespace locstudio
