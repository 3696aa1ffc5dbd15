#include "server/client_text.h"

#include <cstdio>

namespace exomap::server {
namespace {

// `text` with its control bytes written as \n or \xHH.
std::string EscapeControlBytes(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (unsigned char c : text) {
    if (c == '\n') {
      out += "\\n";
    } else if (c < 0x20 || c == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

}  // namespace

std::string ClientText(std::string_view text, size_t max_bytes) {
  const std::string_view kept = text.substr(0, max_bytes);
  std::string out;
  out.reserve(kept.size() + 16);
  for (unsigned char c : kept) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '"') {
      out += "\\\"";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c < 0x20 || c >= 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (text.size() > max_bytes) out += "...(" + std::to_string(text.size()) + " bytes)";
  return out;
}

std::string BoundedMessage(std::string_view message, size_t max_bytes) {
  std::string escaped = EscapeControlBytes(message);
  if (escaped.size() <= max_bytes) return escaped;
  const size_t tail = max_bytes / 4;
  const size_t marker = 40;  // "...(N bytes omitted)..." with room for N
  const size_t head = max_bytes > tail + marker ? max_bytes - tail - marker : 0;
  const size_t omitted = escaped.size() - head - tail;
  return escaped.substr(0, head) + "...(" + std::to_string(omitted) + " bytes omitted)..." +
         escaped.substr(escaped.size() - tail);
}

}  // namespace exomap::server
