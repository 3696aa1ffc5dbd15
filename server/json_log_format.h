#pragma once
// Log lines as JSON objects, one a line, for log collectors (config `log_format: json`):
//   {"time":"2026-12-22T13:05:01.123","level":"info","message":"..."}
// The message is escaped as JSON requires (quotes, backslashes, control characters), so a
// client string that reaches a log line can never break the object or forge another line.

#include <spdlog/formatter.h>

#include <memory>
#include <string>

namespace exomap::server {

// A formatter for spdlog sinks that writes each record as one JSON object and a newline.
std::unique_ptr<spdlog::formatter> JsonLogFormatter();

// `text` as the inside of a JSON string: `"` and `\` escaped, control characters as \n,
// \t, \r or \u00XX. Bytes of 0x80 and above are kept (UTF-8 passes through).
std::string JsonEscape(std::string_view text);

}  // namespace exomap::server
