#pragma once
// Builds small MCAP files record by record for tests, including broken ones.

#include <cstdint>
#include <string>
#include <vector>

namespace exomap::import::testing {

class McapWriter {
 public:
  McapWriter() { out_.assign("\x89MCAP0\r\n", 8); }

  void Header() { Record(0x01, Str("ros2") + Str("test")); }
  void Schema(uint16_t id, const std::string& name) {
    Record(0x03, U16(id) + Str(name) + Str("ros2msg") + Str(""));
  }
  void Channel(uint16_t id, uint16_t schema, const std::string& topic) {
    Record(0x04, U16(id) + U16(schema) + Str(topic) + Str("cdr") + U32(0));
  }
  // A message record (returned, and appended unless `append` is false).
  std::string Message(uint16_t channel, uint64_t log_time, const std::string& data,
                      bool append = true) {
    std::string r = Rec(0x05, U16(channel) + U32(0) + U64(log_time) + U64(log_time) + data);
    if (append) out_ += r;
    return r;
  }
  // A chunk whose records are stored with `compression` as given (not compressed here).
  void Chunk(const std::string& records, const std::string& compression) {
    Record(0x06, U64(0) + U64(0) + U64(records.size()) + U32(0) + Str(compression) +
                     U64(records.size()) + records);
  }
  void DataEnd() { Record(0x0F, U32(0)); }
  void Footer() {
    Record(0x02, U64(0) + U64(0) + U32(0));
    out_.append("\x89MCAP0\r\n", 8);
  }
  const std::string& bytes() const { return out_; }

  static std::string U16(uint16_t v) { return Le(v, 2); }
  static std::string U32(uint32_t v) { return Le(v, 4); }
  static std::string U64(uint64_t v) { return Le(v, 8); }
  static std::string Str(const std::string& s) { return U32(s.size()) + s; }
  static std::string Rec(uint8_t op, const std::string& body) {
    return std::string(1, char(op)) + U64(body.size()) + body;
  }

 private:
  void Record(uint8_t op, const std::string& body) { out_ += Rec(op, body); }
  static std::string Le(uint64_t v, int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += char((v >> (8 * i)) & 0xff);
    return s;
  }
  std::string out_;
};

}  // namespace exomap::import::testing
