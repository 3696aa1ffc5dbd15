// ReadFileBytes: what the tokens file, the TLS files and `exomap localize` read through it.

#include "core/common/file_bytes.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace exomap::core {
namespace {

TEST(FileBytesTest, ReadsEveryByteAndNamesAMissingFile) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("exomap_file_bytes_" + std::to_string(::getpid()));
  const std::string bytes("PNG\0\r\n\xff end", 11);
  std::ofstream(path, std::ios::binary) << bytes;
  StatusOr<std::string> read = ReadFileBytes(path);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(*read, bytes);
  std::filesystem::remove(path);

  StatusOr<std::string> missing = ReadFileBytes(path);
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(missing.status().message(), path.string() + ": cannot open");
}

}  // namespace
}  // namespace exomap::core
