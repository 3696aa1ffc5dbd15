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

}  // namespace exomap::server
