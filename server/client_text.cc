#include "server/client_text.h"

#include <cstdio>

namespace exomap::server {
namespace {

// `text` with every byte for which `escape(byte)` holds written as \n, \\, \" or \xHH.
template <typename EscapePredicate>
std::string Escaped(std::string_view text, EscapePredicate escape) {
  std::string out;
  out.reserve(text.size() + 16);
  for (unsigned char c : text) {
    if (!escape(c)) {
      out += static_cast<char>(c);
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\\') {
      out += "\\\\";
    } else if (c == '"') {
      out += "\\\"";
    } else {
      char hex[5];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      out += hex;
    }
  }
  return out;
}

}  // namespace

std::string ClientText(std::string_view text, size_t max_bytes) {
  std::string out = Escaped(text.substr(0, max_bytes), [](unsigned char c) {
    return c < 0x20 || c >= 0x7f || c == '"' || c == '\\';
  });
  if (text.size() > max_bytes) out += "...(" + std::to_string(text.size()) + " bytes)";
  return out;
}

std::string BoundedMessage(std::string_view message, size_t max_bytes) {
  std::string escaped =
      Escaped(message, [](unsigned char c) { return c < 0x20 || c == 0x7f; });
  if (escaped.size() <= max_bytes) return escaped;
  const size_t tail = max_bytes / 4;
  const size_t marker = 40;  // "...(N bytes omitted)..." with room for N
  const size_t head = max_bytes > tail + marker ? max_bytes - tail - marker : 0;
  const size_t omitted = escaped.size() - head - tail;
  return escaped.substr(0, head) + "...(" + std::to_string(omitted) + " bytes omitted)..." +
         escaped.substr(escaped.size() - tail);
}

}  // namespace exomap::server
