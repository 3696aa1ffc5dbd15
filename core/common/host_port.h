#pragma once
// The port of a HOST:PORT address, read without exceptions (std::stoi on "99999999999"
// throws), for the daemon's --listen and the client's --server alike.

#include <optional>
#include <string>

namespace exomap::core {

// The number after the last ':' of `address` when it is 0..65535 written in decimal digits
// and a non-empty host comes before the ':'; nullopt otherwise.
std::optional<int> PortOf(const std::string& address);

}  // namespace exomap::core
