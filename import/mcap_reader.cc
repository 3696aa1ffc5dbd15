// MCAP files as rosbag2 writes them: records in file order, messages inside (possibly
// compressed) chunks, channels and schemas before their messages, an optional summary.

#include "import/mcap_reader.h"

#include <zlib.h>

#include <cstring>
#include <fstream>
#include <map>

#include "import/bag_reader.h"

namespace exomap::import {
namespace mcap {

bool Cursor::Need(uint64_t n) {
  if (!ok_ || n > size_ - pos_) ok_ = false;
  return ok_;
}

#define EXOMAP_MCAP_SCALAR(Name, T)                \
  T Cursor::Name() {                               \
    if (!Need(sizeof(T))) return 0;                \
    T v = 0;                                       \
    for (size_t i = 0; i < sizeof(T); ++i) {       \
      v |= T(uint8_t(data_[pos_ + i])) << (8 * i); \
    }                                              \
    pos_ += sizeof(T);                             \
    return v;                                      \
  }
EXOMAP_MCAP_SCALAR(U8, uint8_t)
EXOMAP_MCAP_SCALAR(U16, uint16_t)
EXOMAP_MCAP_SCALAR(U32, uint32_t)
EXOMAP_MCAP_SCALAR(U64, uint64_t)
#undef EXOMAP_MCAP_SCALAR

std::string Cursor::Bytes(uint64_t n) {
  if (!Need(n)) return "";
  std::string s(data_ + pos_, n);
  pos_ += n;
  return s;
}

std::string Cursor::String() {
  const uint32_t n = U32();
  return Bytes(n);
}

std::string Cursor::Rest() { return Bytes(remaining()); }

std::string_view Cursor::View(uint64_t n) {
  if (!Need(n)) return {};
  std::string_view v(data_ + pos_, n);
  pos_ += n;
  return v;
}

}  // namespace mcap

namespace {

using core::InvalidArgument;
using core::Status;

struct ChannelInfo {
  std::string topic;
  uint16_t schema_id = 0;
  std::string encoding;
};

// What one pass over the records keeps: channels and schemas seen, per-topic progress.
struct Pass {
  const std::set<std::string>* filter = nullptr;  // nullptr: every topic
  const MessageVisitor* visit = nullptr;          // nullptr: only count
  std::map<uint16_t, ChannelInfo> channels;
  std::map<uint16_t, std::string> schemas;
  std::map<std::string, int64_t> count;
  std::map<std::string, int64_t> last_time;
  bool data_end = false;
  mcap::Buffer record, chunk;  // reused between records: no allocation per message
};

class McapReader : public BagReader {
 public:
  explicit McapReader(std::filesystem::path file) : file_(std::move(file)) {}

  Status Open();
  const std::vector<BagTopic>& topics() const override { return topics_; }
  Status Read(const std::set<std::string>& topic_names, const MessageVisitor& visit) override;
  std::string description() const override { return file_.string(); }

 private:
  std::string Name() const { return file_.filename().string(); }
  Status Fail(const std::string& message) const { return InvalidArgument(Name() + ": " + message); }
  // Streams every record after the magic through HandleRecord until DataEnd or the footer.
  Status RunPass(Pass* pass);
  Status HandleRecord(uint8_t opcode, std::string_view body, uint64_t offset, Pass* pass);
  Status HandleChunk(std::string_view body, uint64_t offset, Pass* pass);
  Status HandleMessage(std::string_view body, uint64_t offset, Pass* pass);
  // Reads channels, schemas and per-channel counts from the summary; false if there is none
  // usable (the caller then scans the file).
  bool LoadSummary();
  void SetTopics(const std::map<uint16_t, ChannelInfo>& channels,
                 const std::map<uint16_t, std::string>& schemas,
                 const std::map<std::string, int64_t>& counts);

  std::filesystem::path file_;
  uint64_t file_size_ = 0;
  std::vector<BagTopic> topics_;
  std::map<std::string, size_t> topic_index_;
};

Status McapReader::Open() {
  std::error_code ec;
  file_size_ = std::filesystem::file_size(file_, ec);
  if (ec) return core::NotFound(file_.string() + ": cannot read: " + ec.message());
  std::ifstream in(file_, std::ios::binary);
  char magic[mcap::kMagicSize] = {};
  in.read(magic, sizeof(magic));
  if (!in || std::memcmp(magic, mcap::kMagic, mcap::kMagicSize) != 0) {
    return Fail("not an MCAP file (bad magic bytes)");
  }
  if (LoadSummary()) return Status::Ok();
  Pass pass;
  EXOMAP_RETURN_IF_ERROR(RunPass(&pass));
  SetTopics(pass.channels, pass.schemas, pass.count);
  return Status::Ok();
}

void McapReader::SetTopics(const std::map<uint16_t, ChannelInfo>& channels,
                           const std::map<uint16_t, std::string>& schemas,
                           const std::map<std::string, int64_t>& counts) {
  std::map<std::string, BagTopic> by_name;
  for (const auto& [id, c] : channels) {
    BagTopic& t = by_name[c.topic];
    t.name = c.topic;
    if (auto s = schemas.find(c.schema_id); s != schemas.end()) t.type = s->second;
    t.serialization_format = c.encoding;
    if (auto n = counts.find(c.topic); n != counts.end()) t.message_count = n->second;
  }
  topics_.clear();
  topic_index_.clear();
  for (auto& [name, t] : by_name) {
    topic_index_[name] = topics_.size();
    topics_.push_back(std::move(t));
  }
}

bool McapReader::LoadSummary() {
  constexpr uint64_t kFooterRecord = 1 + 8 + 20;
  if (file_size_ < 2 * mcap::kMagicSize + kFooterRecord) return false;
  std::ifstream in(file_, std::ios::binary);
  std::string tail(kFooterRecord + mcap::kMagicSize, '\0');
  in.seekg(static_cast<std::streamoff>(file_size_ - tail.size()));
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  if (!in || tail.compare(kFooterRecord, mcap::kMagicSize, mcap::kMagic, mcap::kMagicSize) != 0 ||
      uint8_t(tail[0]) != mcap::kFooter) {
    return false;
  }
  mcap::Cursor footer(tail.data() + 9, 20);
  const uint64_t summary_start = footer.U64();
  const uint64_t summary_end = file_size_ - tail.size();
  if (summary_start == 0 || summary_start > summary_end) return false;
  std::string summary(summary_end - summary_start, '\0');
  in.seekg(static_cast<std::streamoff>(summary_start));
  in.read(summary.data(), static_cast<std::streamsize>(summary.size()));
  if (!in) return false;
  std::map<uint16_t, ChannelInfo> channels;
  std::map<uint16_t, std::string> schemas;
  std::map<uint16_t, uint64_t> channel_counts;
  bool have_statistics = false;
  mcap::Cursor records(summary.data(), summary.size());
  while (records.remaining() > 0) {
    const uint8_t op = records.U8();
    const std::string body = records.Bytes(records.U64());
    if (!records.ok()) return false;
    mcap::Cursor c(body.data(), body.size());
    if (op == mcap::kSchema) {
      const uint16_t id = c.U16();
      schemas[id] = c.String();
    } else if (op == mcap::kChannel) {
      const uint16_t id = c.U16();
      ChannelInfo info;
      info.schema_id = c.U16();
      info.topic = c.String();
      info.encoding = c.String();
      channels[id] = info;
    } else if (op == mcap::kStatistics) {
      c.U64();                              // message_count
      c.U16();                              // schema_count
      for (int i = 0; i < 4; ++i) c.U32();  // channel, attachment, metadata, chunk counts
      c.U64();                              // message_start_time
      c.U64();                              // message_end_time
      // channel_message_counts: map<uint16, uint64> prefixed by its byte length
      const std::string entries = c.Bytes(c.U32());
      mcap::Cursor e(entries.data(), entries.size());
      while (e.ok() && e.remaining() > 0) {
        const uint16_t id = e.U16();
        channel_counts[id] = e.U64();
      }
      if (!e.ok()) return false;
      have_statistics = true;
    }
    if (!c.ok()) return false;
  }
  if (!have_statistics || channels.empty()) return false;
  std::map<std::string, int64_t> counts;
  for (const auto& [id, info] : channels) counts[info.topic] += int64_t(channel_counts[id]);
  SetTopics(channels, schemas, counts);
  return true;
}

Status McapReader::Read(const std::set<std::string>& topic_names, const MessageVisitor& visit) {
  for (const std::string& name : topic_names) {
    if (!topic_index_.count(name)) return Fail("no topic " + name + " in the bag");
  }
  Pass pass;
  pass.filter = topic_names.empty() ? nullptr : &topic_names;
  pass.visit = &visit;
  return RunPass(&pass);
}

Status McapReader::RunPass(Pass* pass) {
  std::ifstream in(file_, std::ios::binary);
  in.seekg(mcap::kMagicSize);
  uint64_t offset = mcap::kMagicSize;
  while (!pass->data_end) {
    char head[9];
    in.read(head, sizeof(head));
    if (in.gcount() == 0) break;
    if (in.gcount() != sizeof(head)) {
      return Fail("truncated: record header at byte " + std::to_string(offset) + " is cut off");
    }
    mcap::Cursor h(head, sizeof(head));
    const uint8_t opcode = h.U8();
    const uint64_t length = h.U64();
    if (length > file_size_ - offset - sizeof(head)) {
      return Fail("truncated: record (opcode 0x" + std::to_string(opcode) + ") at byte " +
                  std::to_string(offset) + " needs " + std::to_string(length) +
                  " bytes, the file has " + std::to_string(file_size_ - offset - sizeof(head)) +
                  " left");
    }
    if (opcode == mcap::kFooter) break;
    std::string body(length, '\0');
    in.read(body.data(), static_cast<std::streamsize>(length));
    if (uint64_t(in.gcount()) != length)
      return Fail("read error at byte " + std::to_string(offset));
    EXOMAP_RETURN_IF_ERROR(HandleRecord(opcode, body, offset, pass));
    offset += sizeof(head) + length;
  }
  if (!pass->data_end) {
    // A file that stops without DataEnd or a footer lost its end: say so, but only after
    // every complete message was delivered.
    return Fail("truncated: the file ends at byte " + std::to_string(offset) +
                " without a data-end record or footer");
  }
  return Status::Ok();
}

Status McapReader::HandleRecord(uint8_t opcode, std::string_view body, uint64_t offset,
                                Pass* pass) {
  mcap::Cursor c(body.data(), body.size());
  switch (opcode) {
    case mcap::kSchema: {
      const uint16_t id = c.U16();
      std::string name = c.String();
      if (!c.ok()) return Fail("schema record at byte " + std::to_string(offset) + " is malformed");
      pass->schemas[id] = std::move(name);
      return Status::Ok();
    }
    case mcap::kChannel: {
      const uint16_t id = c.U16();
      ChannelInfo info;
      info.schema_id = c.U16();
      info.topic = c.String();
      info.encoding = c.String();
      if (!c.ok())
        return Fail("channel record at byte " + std::to_string(offset) + " is malformed");
      pass->channels[id] = std::move(info);
      return Status::Ok();
    }
    case mcap::kChunk:
      return HandleChunk(body, offset, pass);
    case mcap::kMessage:
      return HandleMessage(body, offset, pass);
    case mcap::kDataEnd:
      pass->data_end = true;
      return Status::Ok();
    default:
      return Status::Ok();  // header, indexes, attachments, metadata: not needed
  }
}

Status McapReader::HandleChunk(std::string_view body, uint64_t offset, Pass* pass) {
  mcap::Cursor c(body.data(), body.size());
  c.U64(), c.U64();  // message start and end time
  const uint64_t uncompressed_size = c.U64();
  const uint32_t crc = c.U32();
  const std::string compression = c.String();
  const uint64_t n = c.U64();
  const std::string_view compressed = c.View(n);
  const std::string where = "chunk at byte " + std::to_string(offset) + ": ";
  if (!c.ok()) return Fail(where + "malformed (its lengths exceed the record)");
  if (uncompressed_size > mcap::kMaxChunkBytes) {
    return Fail(where + "claims " + std::to_string(uncompressed_size) + " uncompressed bytes");
  }
  char* records = pass->chunk.Reserve(uncompressed_size);
  Status unpacked = mcap::DecompressInto(compression, compressed, records, uncompressed_size);
  if (!unpacked.ok()) return Fail(where + unpacked.message());
  if (crc != 0) {
    const uLong actual = crc32_z(0L, reinterpret_cast<const Bytef*>(records), uncompressed_size);
    if (actual != crc) return Fail(where + "CRC mismatch: the chunk is corrupt");
  }
  mcap::Cursor r(records, uncompressed_size);
  while (r.remaining() > 0) {
    const uint8_t op = r.U8();
    const std::string_view inner = r.View(r.U64());
    if (!r.ok()) return Fail(where + "a record inside the chunk is cut off");
    if (op == mcap::kChunk) return Fail(where + "holds a nested chunk");
    EXOMAP_RETURN_IF_ERROR(HandleRecord(op, inner, offset, pass));
  }
  return Status::Ok();
}

Status McapReader::HandleMessage(std::string_view body, uint64_t offset, Pass* pass) {
  mcap::Cursor c(body.data(), body.size());
  const uint16_t channel_id = c.U16();
  c.U32();  // sequence
  const uint64_t log_time = c.U64();
  c.U64();  // publish time
  if (!c.ok()) return Fail("message record near byte " + std::to_string(offset) + " is malformed");
  auto channel = pass->channels.find(channel_id);
  if (channel == pass->channels.end()) {
    return Fail("message near byte " + std::to_string(offset) + " uses channel " +
                std::to_string(channel_id) + ", which no channel record defined before it");
  }
  const std::string& topic = channel->second.topic;
  const int64_t index = pass->count[topic]++;
  const int64_t t = static_cast<int64_t>(log_time);
  auto last = pass->last_time.find(topic);
  if (last != pass->last_time.end() && t < last->second) {
    return Fail("topic " + topic + " message " + std::to_string(index) +
                ": timestamps out of order (log time " + std::to_string(t) + " ns after " +
                std::to_string(last->second) + " ns)");
  }
  pass->last_time[topic] = t;
  if (!pass->visit || (pass->filter && !pass->filter->count(topic))) return Status::Ok();
  auto known = topic_index_.find(topic);
  if (known == topic_index_.end()) {
    return Fail("topic " + topic + " message " + std::to_string(index) +
                ": channel missing from the summary");
  }
  BagMessage message;
  message.topic = &topics_[known->second];
  message.log_time_ns = t;
  message.index = index;
  message.data = c.Rest();
  return (*pass->visit)(message);
}

}  // namespace

core::StatusOr<std::unique_ptr<BagReader>> OpenMcap(const std::filesystem::path& file) {
  auto reader = std::make_unique<McapReader>(file);
  EXOMAP_RETURN_IF_ERROR(reader->Open());
  return std::unique_ptr<BagReader>(std::move(reader));
}

}  // namespace exomap::import
