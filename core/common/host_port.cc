#include "core/common/host_port.h"

namespace exomap::core {

std::optional<int> PortOf(const std::string& address) {
  const size_t colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0) return std::nullopt;
  const std::string digits = address.substr(colon + 1);
  if (digits.empty() || digits.size() > 5 ||
      digits.find_first_not_of("0123456789") != std::string::npos) {
    return std::nullopt;
  }
  const int port = std::stoi(digits);  // at most 5 digits: cannot throw
  if (port > 65535) return std::nullopt;
  return port;
}

}  // namespace exomap::core
