// rosbag2's SQLite3 storage (.db3): tables topics(id, name, type, serialization_format, ...)
// and messages(id, topic_id, timestamp, data), read-only and without touching the file.

#include <sqlite3.h>

#include <map>

#include "import/bag_reader.h"

namespace exomap::import {
namespace {

using core::InvalidArgument;
using core::Status;

// Owns a prepared statement.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) stmt_ = nullptr;
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return stmt_; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

std::string Text(sqlite3_stmt* s, int column) {
  const unsigned char* t = sqlite3_column_text(s, column);
  return t ? reinterpret_cast<const char*>(t) : "";
}

class Db3Reader : public BagReader {
 public:
  explicit Db3Reader(std::filesystem::path file) : file_(std::move(file)) {}
  ~Db3Reader() override { sqlite3_close(db_); }

  Status Open();
  const std::vector<BagTopic>& topics() const override { return topics_; }
  Status Read(const std::set<std::string>& topic_names, const MessageVisitor& visit) override;
  std::string description() const override { return file_.string(); }

 private:
  Status Fail(const std::string& message) const {
    return InvalidArgument(file_.filename().string() + ": " + message);
  }
  Status SqlFail(const std::string& what) const {
    return Fail(what + ": sqlite: " + sqlite3_errmsg(db_));
  }
  Status LoadTopics();

  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
  std::vector<BagTopic> topics_;
  std::map<int64_t, size_t> topic_of_id_;  // topics.id -> index in topics_
};

Status Db3Reader::Open() {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file_, ec))
    return core::NotFound(file_.string() + ": missing");
  // immutable=1: no journal or lock files next to a bag that may sit on a read-only disk.
  const std::string uri = "file:" + file_.string() + "?immutable=1";
  if (sqlite3_open_v2(uri.c_str(), &db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr) !=
      SQLITE_OK) {
    return SqlFail("cannot open");
  }
  return LoadTopics();
}

Status Db3Reader::LoadTopics() {
  Statement topics(db_, "SELECT id, name, type, serialization_format FROM topics ORDER BY name");
  if (!topics.get()) return SqlFail("not a rosbag2 SQLite bag (no table topics)");
  std::map<int64_t, BagTopic> by_id;
  int rc;
  while ((rc = sqlite3_step(topics.get())) == SQLITE_ROW) {
    BagTopic t;
    t.name = Text(topics.get(), 1);
    t.type = Text(topics.get(), 2);
    t.serialization_format = Text(topics.get(), 3);
    topic_of_id_[sqlite3_column_int64(topics.get(), 0)] = topics_.size();
    topics_.push_back(std::move(t));
  }
  if (rc != SQLITE_DONE) return SqlFail("reading table topics");
  Statement counts(db_, "SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id");
  if (!counts.get()) return SqlFail("not a rosbag2 SQLite bag (no table messages)");
  while ((rc = sqlite3_step(counts.get())) == SQLITE_ROW) {
    auto it = topic_of_id_.find(sqlite3_column_int64(counts.get(), 0));
    if (it == topic_of_id_.end()) {
      return Fail("table messages refers to topic id " +
                  std::to_string(sqlite3_column_int64(counts.get(), 0)) +
                  ", which table topics lacks");
    }
    topics_[it->second].message_count = sqlite3_column_int64(counts.get(), 1);
  }
  if (rc != SQLITE_DONE) return SqlFail("counting messages");
  return Status::Ok();
}

Status Db3Reader::Read(const std::set<std::string>& topic_names, const MessageVisitor& visit) {
  std::string ids;
  for (const std::string& name : topic_names) {
    const BagTopic* t = FindTopic(name);
    if (!t) return Fail("no topic " + name + " in the bag");
    for (const auto& [id, index] : topic_of_id_) {
      if (&topics_[index] == t) ids += (ids.empty() ? "" : ",") + std::to_string(id);
    }
  }
  std::string sql = "SELECT topic_id, timestamp, data FROM messages";
  if (!ids.empty()) sql += " WHERE topic_id IN (" + ids + ")";
  sql += " ORDER BY timestamp, id";
  Statement rows(db_, sql);
  if (!rows.get()) return SqlFail("reading table messages");
  std::vector<int64_t> next_index(topics_.size(), 0);
  int64_t delivered = 0;
  int rc;
  while ((rc = sqlite3_step(rows.get())) == SQLITE_ROW) {
    auto it = topic_of_id_.find(sqlite3_column_int64(rows.get(), 0));
    if (it == topic_of_id_.end()) return Fail("message with an unknown topic id");
    BagMessage m;
    m.topic = &topics_[it->second];
    m.log_time_ns = sqlite3_column_int64(rows.get(), 1);
    m.index = next_index[it->second]++;
    const void* blob = sqlite3_column_blob(rows.get(), 2);
    m.data.assign(static_cast<const char*>(blob), blob ? sqlite3_column_bytes(rows.get(), 2) : 0);
    EXOMAP_RETURN_IF_ERROR(visit(m));
    ++delivered;
  }
  if (rc != SQLITE_DONE) {
    return SqlFail("reading table messages after " + std::to_string(delivered) + " messages");
  }
  return Status::Ok();
}

}  // namespace

core::StatusOr<std::unique_ptr<BagReader>> OpenDb3(const std::filesystem::path& file) {
  auto reader = std::make_unique<Db3Reader>(file);
  EXOMAP_RETURN_IF_ERROR(reader->Open());
  return std::unique_ptr<BagReader>(std::move(reader));
}

}  // namespace exomap::import
