#pragma once
// Reading a whole file into memory, and writing one whole or not at all.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

#include "core/common/status.h"

namespace exomap::core {

// The whole contents of the file at `path`, byte for byte. NotFound ("PATH: cannot open")
// when it cannot be opened, DataLoss ("PATH: read error") when reading it fails.
StatusOr<std::string> ReadFileBytes(const std::filesystem::path& path);

// Writes `file` whole or not at all: `write` fills FILE.partial, which becomes FILE once
// `write` returned Ok and every byte was written. On any failure FILE.partial is removed,
// FILE is left as it was, and the error is `write`'s or InvalidArgument("cannot write ...").
Status WriteFileWhole(const std::filesystem::path& file,
                      const std::function<Status(std::ostream&)>& write);

}  // namespace exomap::core
