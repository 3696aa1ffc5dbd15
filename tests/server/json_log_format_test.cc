// JSON log lines: every record is one object a collector can parse, whatever the message
// holds (a client's quotes, newlines or terminal escapes must not break or forge a line).
#include "server/json_log_format.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>
#include <sstream>

namespace exomap::server {
namespace {

// The lines `log` writes through the JSON formatter.
std::vector<std::string> LoggedLines(const std::function<void(spdlog::logger&)>& log) {
  std::ostringstream out;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(out);
  spdlog::logger logger("json-test", sink);
  logger.set_formatter(JsonLogFormatter());
  logger.set_level(spdlog::level::trace);
  log(logger);
  logger.flush();
  std::vector<std::string> lines;
  std::istringstream in(out.str());
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(JsonLogFormatTest, EachRecordIsOneObjectWithTimeLevelAndMessage) {
  const auto lines = LoggedLines([](spdlog::logger& log) {
    log.info("session {} merged", 7);
    log.warn("slow merge");
  });
  ASSERT_EQ(lines.size(), 2u);
  const auto first = nlohmann::json::parse(lines[0]);
  EXPECT_EQ(first.at("level"), "info");
  EXPECT_EQ(first.at("message"), "session 7 merged");
  EXPECT_EQ(first.at("time").get<std::string>().size(), 23u);  // 2026-12-22T13:05:01.123
  EXPECT_EQ(nlohmann::json::parse(lines[1]).at("level"), "warning");
}

TEST(JsonLogFormatTest, AHostileMessageStaysInsideItsOwnLine) {
  const std::string hostile = "id \"x\"\n{\"level\":\"critical\"} \x1b[31mred\\ \t\x01";
  const auto lines = LoggedLines([&](spdlog::logger& log) { log.error("refused {}", hostile); });
  ASSERT_EQ(lines.size(), 1u) << "a newline in the message must not start another line";
  const auto record = nlohmann::json::parse(lines[0]);
  EXPECT_EQ(record.at("level"), "error");
  EXPECT_EQ(record.at("message"), "refused " + hostile) << "escaped, not altered";
  EXPECT_EQ(lines[0].find('\x1b'), std::string::npos) << "no raw terminal escape";
}

TEST(JsonLogFormatTest, EscapesWhatJsonRequires) {
  EXPECT_EQ(JsonEscape("a\"b\\c"), "a\\\"b\\\\c");
  EXPECT_EQ(JsonEscape("\n\r\t"), "\\n\\r\\t");
  EXPECT_EQ(JsonEscape(std::string("\x00\x1f\x7f", 3)), "\\u0000\\u001f\\u007f");
  EXPECT_EQ(JsonEscape("café"), "café");
}

}  // namespace
}  // namespace exomap::server
