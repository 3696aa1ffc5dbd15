// ReadFileBytes: what the tokens file, the TLS files and `exomap localize` read through it.
// WriteFileWhole: what the map and graph exports write through it.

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

TEST(FileBytesTest, AFileIsWrittenWholeOrNotAtAll) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("exomap_file_whole_" + std::to_string(::getpid()));
  const std::filesystem::path partial = path.string() + ".partial";
  ASSERT_TRUE(WriteFileWhole(path, [](std::ostream& out) {
                out << "first";
                return Status::Ok();
              }).ok());
  EXPECT_EQ(*ReadFileBytes(path), "first");
  EXPECT_FALSE(std::filesystem::exists(partial));

  // A writer that fails halfway leaves the earlier file and no partial one.
  const Status failed = WriteFileWhole(path, [](std::ostream& out) {
    out << "half of the second";
    return DataLoss("the stream broke");
  });
  EXPECT_EQ(failed.code(), StatusCode::kDataLoss);
  EXPECT_EQ(*ReadFileBytes(path), "first");
  EXPECT_FALSE(std::filesystem::exists(partial));

  // A directory cannot be replaced by the file: the error names it, nothing is left behind.
  std::filesystem::remove(path);
  std::filesystem::create_directory(path);
  std::filesystem::create_directory(path / "inside");
  EXPECT_EQ(WriteFileWhole(path, [](std::ostream&) { return Status::Ok(); }).code(),
            StatusCode::kInvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(partial));
  std::filesystem::remove_all(path);
}

}  // namespace
}  // namespace exomap::core
