// An upload's keyframes wait on disk, in a file that has no name: what is written is read
// back intact, and nothing is left in the store's directory.

#include "server/upload_spool.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

namespace exomap::server {
namespace {

class UploadSpoolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("exomap-spool-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  bool DirectoryIsEmpty() const { return std::filesystem::is_empty(dir_); }

  std::filesystem::path dir_;
};

TEST_F(UploadSpoolTest, KeyframesAreReadBackAsWrittenInVertexOrderAndLeaveNoFile) {
  auto spool = UploadSpool::Create(dir_.string());
  ASSERT_TRUE(spool.ok()) << spool.status().ToString();
  const std::string big(3 << 20, 'x');
  const std::string with_zeros("a\0b\0c", 5);
  ASSERT_TRUE((*spool)->Append(7, big).ok());
  ASSERT_TRUE((*spool)->Append(2, with_zeros).ok());
  EXPECT_TRUE(DirectoryIsEmpty()) << "the spool file has a name";
  EXPECT_EQ(*(*spool)->Read(7), big);
  EXPECT_EQ(*(*spool)->Read(2), with_zeros);
  std::vector<int64_t> order;
  for (const auto& [id, extent] : (*spool)->keyframes()) order.push_back(id);
  EXPECT_EQ(order, (std::vector<int64_t>{2, 7}));
  EXPECT_EQ((*spool)->Read(3).status().code(), core::StatusCode::kNotFound);
  EXPECT_EQ((*spool)->Append(2, "again").code(), core::StatusCode::kInvalidArgument);
  spool.value().reset();
  EXPECT_TRUE(DirectoryIsEmpty());
}

TEST_F(UploadSpoolTest, ADirectoryWithoutRoomIsUnavailableAndTheClientIsNotToldThePath) {
  const std::string missing = (dir_ / "no-such-dir").string();
  auto spool = UploadSpool::Create(missing);
  ASSERT_FALSE(spool.ok());
  EXPECT_EQ(spool.status().code(), core::StatusCode::kUnavailable);
  EXPECT_EQ(spool.status().message().find(missing), std::string::npos);
}

TEST(SpoolDirectoryTest, IsTheStoresDirectory) {
  EXPECT_EQ(SpoolDirectoryOf("/var/lib/exomap/exomap.db"), "/var/lib/exomap");
  EXPECT_EQ(SpoolDirectoryOf("exomap.db"), ".");
  EXPECT_EQ(SpoolDirectoryOf(":memory:"), std::filesystem::temp_directory_path().string());
}

}  // namespace
}  // namespace exomap::server
