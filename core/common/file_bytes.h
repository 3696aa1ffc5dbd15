#pragma once
// Reading a whole file into memory.

#include <filesystem>
#include <string>

#include "core/common/status.h"

namespace exomap::core {

// The whole contents of the file at `path`, byte for byte. NotFound ("PATH: cannot open")
// when it cannot be opened, DataLoss ("PATH: read error") when reading it fails.
StatusOr<std::string> ReadFileBytes(const std::filesystem::path& path);

}  // namespace exomap::core
