#pragma once
// Client-supplied strings made safe to log or echo: bounded and free of control bytes.

#include <cstddef>
#include <string>
#include <string_view>

namespace exomap::server {

// At most `max_bytes` of `text`, with every byte that is not printable ASCII (control bytes,
// newlines, ANSI escapes, DEL, bytes >= 0x80), '"' and '\' written as \xHH, \", \\ or \n;
// when `text` is longer, "...(N bytes)" follows. The result never contains a newline.
std::string ClientText(std::string_view text, size_t max_bytes = 128);

// A status message safe to send and log whoever wrote its parts: control bytes (newlines,
// ANSI escapes, DEL) as \xHH or \n, other bytes kept (UTF-8 stays readable), and at most
// `max_bytes` long: a longer message keeps its start and its end (where the reason usually
// is) around "...(N bytes omitted)...". A client's 4 MiB id thus yields our short error,
// never gRPC's refusal of oversized trailing metadata.
std::string BoundedMessage(std::string_view message, size_t max_bytes = 1024);

}  // namespace exomap::server
