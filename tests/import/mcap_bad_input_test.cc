// The bag readers on broken input: truncated files, unknown compression, missing topics,
// timestamps out of order, broken SQLite bags. Each is an error naming the file and, where
// a message is at fault, its topic and index; none crashes.

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include "import/bag_reader.h"
#include "import/mcap_reader.h"
#include "tests/import/mcap_writer.h"
#include "tests/storage/store_test_util.h"

namespace exomap::import {
namespace {

namespace fs = std::filesystem;
using testing::McapWriter;

fs::path WriteFile(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// Reads every message; returns the status and the number delivered.
core::Status ReadAll(const fs::path& file, int* delivered = nullptr) {
  auto bag = OpenBag(file);
  if (!bag.ok()) return bag.status();
  int n = 0;
  core::Status s = (*bag)->Read({}, [&](const BagMessage&) {
    ++n;
    return core::Status::Ok();
  });
  if (delivered) *delivered = n;
  return s;
}

McapWriter ThreeMessages(bool in_chunk, const std::string& compression = "") {
  McapWriter w;
  w.Header();
  w.Schema(1, "std_msgs/msg/String");
  w.Channel(1, 1, "/chatter");
  std::string records;
  for (int i = 0; i < 3; ++i) {
    records +=
        w.Message(1, 1000 + i, std::string("\x00\x01\x00\x00\x02\x00\x00\x00x\x00", 10), !in_chunk);
  }
  if (in_chunk) w.Chunk(records, compression);
  w.DataEnd();
  w.Footer();
  return w;
}

TEST(McapBadInput, WellFormedFilesRead) {
  const exomap::storage::testing::TempDir tmp;
  const fs::path& dir = tmp.path();
  int n = 0;
  EXPECT_TRUE(ReadAll(WriteFile(dir / "plain.mcap", ThreeMessages(false).bytes()), &n).ok());
  EXPECT_EQ(n, 3);
  EXPECT_TRUE(ReadAll(WriteFile(dir / "chunk.mcap", ThreeMessages(true).bytes()), &n).ok());
  EXPECT_EQ(n, 3);
}

TEST(McapBadInput, EveryTruncationIsAnErrorNamingTheFile) {
  const exomap::storage::testing::TempDir tmp;
  const fs::path& dir = tmp.path();
  for (bool chunked : {false, true}) {
    const std::string bytes = ThreeMessages(chunked).bytes();
    // Cutting anywhere before the data-end record loses data; the reader must say so.
    const size_t data_end = bytes.size() - (1 + 8 + 20 + 8) - (1 + 8 + 4);
    for (size_t n = 0; n < data_end; n += 3) {
      const fs::path f = WriteFile(dir / "cut.mcap", bytes.substr(0, n));
      core::Status s = ReadAll(f);
      ASSERT_FALSE(s.ok()) << "cut at " << n;
      EXPECT_NE(s.message().find("cut.mcap"), std::string::npos) << s.ToString();
    }
  }
}

TEST(McapBadInput, UnknownCompressionIsNamed) {
  const exomap::storage::testing::TempDir tmp;
  const fs::path& dir = tmp.path();
  core::Status s = ReadAll(WriteFile(dir / "brotli.mcap", ThreeMessages(true, "brotli").bytes()));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("unknown compression 'brotli'"), std::string::npos) << s.ToString();
  EXPECT_NE(s.message().find("brotli.mcap"), std::string::npos);
}

TEST(McapBadInput, CorruptCompressedChunkIsAnError) {
  for (const char* compression : {"zstd", "lz4"}) {
    auto out = mcap::Decompress(compression, "definitely not compressed", 100);
    ASSERT_FALSE(out.ok()) << compression;
    EXPECT_NE(out.status().message().find(compression), std::string::npos);
  }
}

TEST(McapBadInput, TimestampsOutOfOrderNameTopicAndIndex) {
  McapWriter w;
  w.Header();
  w.Schema(1, "std_msgs/msg/String");
  w.Channel(1, 1, "/chatter");
  w.Message(1, 2000, std::string("\x00\x01\x00\x00", 4));
  w.Message(1, 3000, std::string("\x00\x01\x00\x00", 4));
  w.Message(1, 2500, std::string("\x00\x01\x00\x00", 4));
  w.DataEnd();
  w.Footer();
  const exomap::storage::testing::TempDir tmp;
  core::Status s = ReadAll(WriteFile(tmp.path() / "order.mcap", w.bytes()));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("order.mcap: topic /chatter message 2: timestamps out of order"),
            std::string::npos)
      << s.ToString();
}

TEST(McapBadInput, MessageBeforeItsChannelIsAnError) {
  McapWriter w;
  w.Header();
  w.Message(7, 1, "x");
  w.DataEnd();
  w.Footer();
  const exomap::storage::testing::TempDir tmp;
  core::Status s = ReadAll(WriteFile(tmp.path() / "nochannel.mcap", w.bytes()));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("channel 7"), std::string::npos) << s.ToString();
}

TEST(McapBadInput, MissingTopicAndBadMagic) {
  const exomap::storage::testing::TempDir tmp;
  const fs::path& dir = tmp.path();
  auto bag = OpenBag(WriteFile(dir / "ok.mcap", ThreeMessages(false).bytes()));
  ASSERT_TRUE(bag.ok());
  core::Status s =
      (*bag)->Read({"/camera/image"}, [](const BagMessage&) { return core::Status::Ok(); });
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("ok.mcap: no topic /camera/image"), std::string::npos) << s.ToString();
  auto bad = OpenBag(WriteFile(dir / "text.mcap", "hello, not a bag at all"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("not an MCAP file"), std::string::npos);
}

// Writes a .db3 with rosbag2's schema and the given extra SQL.
fs::path MakeDb3(const fs::path& path, const std::string& sql) {
  fs::remove(path);
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  char* error = nullptr;
  sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  EXPECT_EQ(error, nullptr) << error;
  sqlite3_free(error);
  sqlite3_close(db);
  return path;
}

const char kDb3Schema[] =
    "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
    "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
    "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
    "timestamp INTEGER NOT NULL, data BLOB NOT NULL);";

TEST(Db3BadInput, ReadsInTimeOrderAndRefusesBrokenTables) {
  const exomap::storage::testing::TempDir tmp;
  const fs::path& dir = tmp.path();
  const fs::path good = MakeDb3(
      dir / "good.db3", std::string(kDb3Schema) +
                            "INSERT INTO topics VALUES(1,'/a','std_msgs/msg/String','cdr','');"
                            "INSERT INTO messages VALUES(1,1,300,x'00010000');"
                            "INSERT INTO messages VALUES(2,1,100,x'00010000');");
  auto bag = OpenBag(good);
  ASSERT_TRUE(bag.ok()) << bag.status().ToString();
  std::vector<int64_t> times;
  ASSERT_TRUE((*bag)
                  ->Read({"/a"},
                         [&](const BagMessage& m) {
                           times.push_back(m.log_time_ns);
                           return core::Status::Ok();
                         })
                  .ok());
  EXPECT_EQ(times, (std::vector<int64_t>{100, 300}));
  core::Status missing = (*bag)->Read({"/b"}, [](const BagMessage&) { return core::Status::Ok(); });
  EXPECT_NE(missing.message().find("good.db3: no topic /b"), std::string::npos)
      << missing.ToString();

  auto no_tables = OpenBag(MakeDb3(dir / "empty.db3", "CREATE TABLE other(x);"));
  ASSERT_FALSE(no_tables.ok());
  EXPECT_NE(no_tables.status().message().find("empty.db3: not a rosbag2 SQLite bag"),
            std::string::npos)
      << no_tables.status().ToString();

  auto orphan =
      OpenBag(MakeDb3(dir / "orphan.db3", std::string(kDb3Schema) +
                                              "INSERT INTO messages VALUES(1,9,100,x'00010000');"));
  ASSERT_FALSE(orphan.ok());
  EXPECT_NE(orphan.status().message().find("topic id 9"), std::string::npos);
}

TEST(Db3BadInput, TruncatedFileIsAnErrorNamingIt) {
  const exomap::storage::testing::TempDir tmp;
  const fs::path& dir = tmp.path();
  std::string sql = kDb3Schema;
  sql += "INSERT INTO topics VALUES(1,'/a','std_msgs/msg/String','cdr','');";
  for (int i = 0; i < 200; ++i) {
    sql += "INSERT INTO messages VALUES(" + std::to_string(i + 1) + ",1," + std::to_string(i) +
           ",randomblob(500));";
  }
  const fs::path full = MakeDb3(dir / "full.db3", sql);
  std::ifstream in(full, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (size_t cut : {size_t{0}, size_t{100}, bytes.size() / 2}) {
    core::Status s = ReadAll(WriteFile(dir / "cut.db3", bytes.substr(0, cut)));
    ASSERT_FALSE(s.ok()) << "cut at " << cut;
    EXPECT_NE(s.message().find("cut.db3"), std::string::npos) << s.ToString();
  }
}

}  // namespace
}  // namespace exomap::import
