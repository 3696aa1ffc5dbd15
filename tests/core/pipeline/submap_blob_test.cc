// The stored submap (core/pipeline/session_submap.h) behind the common blob header: format 2
// round-trips, format-1 bytes of earlier releases still read the same, damage is DataLoss.

#include <gtest/gtest.h>

#include "core/common/blob_header.h"
#include "core/pipeline/session_submap.h"

namespace exomap::core::pipeline {
namespace {

SessionSubmap SampleSubmap() {
  SessionSubmap submap;
  Pose a, b;
  a.translation = {1.0, 2.0, 0.5};
  b.translation = {-3.0, 0.25, 0.0};
  b.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  submap.poses = {{4, a}, {9, b}};
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  tree->updateNode(octomap::point3d(0.55f, 0.25f, 0.15f), true);
  tree->updateNode(octomap::point3d(-1.05f, 0.35f, 0.45f), false);
  submap.tree = tree;
  return submap;
}

// The format-1 bytes earlier releases stored: "EXSM", format 1, the pose count, each vertex
// id with translation and quaternion (x, y, z, w), the tree's size and bytes, then a CRC-32
// of all of that.
std::string FormatOneBytes(const SessionSubmap& submap) {
  std::string out = "EXSM";
  auto put = [&out](const auto& v) { out.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  put(uint32_t{1});
  put(static_cast<uint64_t>(submap.poses.size()));
  for (const auto& [id, pose] : submap.poses) {
    put(id);
    for (int i = 0; i < 3; ++i) put(pose.translation[i]);
    for (int i = 0; i < 4; ++i) put(pose.rotation.coeffs()[i]);
  }
  const std::string tree = change::SerializeOctree(*submap.tree);
  put(static_cast<uint64_t>(tree.size()));
  out += tree;
  put(Crc32(out));
  return out;
}

void ExpectSameSubmap(const SessionSubmap& a, const SessionSubmap& b) {
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (const auto& [id, pose] : a.poses) {
    ASSERT_TRUE(b.poses.count(id)) << id;
    EXPECT_EQ(b.poses.at(id).translation, pose.translation);
    EXPECT_EQ(b.poses.at(id).rotation.coeffs(), pose.rotation.coeffs());
  }
  EXPECT_EQ(change::SerializeOctree(*a.tree), change::SerializeOctree(*b.tree));
}

TEST(SubmapBlob, RoundTripsWithTheCommonHeader) {
  const SessionSubmap submap = SampleSubmap();
  const std::string bytes = SerializeSubmap(submap);
  EXPECT_EQ(BlobVersion({"submap", "EXSM", 2}, bytes), 2u);
  StatusOr<SessionSubmap> back = DeserializeSubmap(bytes);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ExpectSameSubmap(submap, *back);
}

TEST(SubmapBlob, SubmapStoredByAnEarlierReleaseReadsTheSame) {
  const SessionSubmap submap = SampleSubmap();
  StatusOr<SessionSubmap> old = DeserializeSubmap(FormatOneBytes(submap));
  ASSERT_TRUE(old.ok()) << old.status().ToString();
  ExpectSameSubmap(submap, *old);
  EXPECT_EQ(SerializeSubmap(*old), SerializeSubmap(submap));
  std::string damaged = FormatOneBytes(submap);
  damaged[20] ^= 0x01;
  EXPECT_EQ(DeserializeSubmap(damaged).status().code(), StatusCode::kDataLoss);
}

TEST(SubmapBlob, AFlippedByteIsDataLoss) {
  std::string bytes = SerializeSubmap(SampleSubmap());
  bytes[kBlobHeaderBytes + 12] ^= 0x01;  // inside the first translation
  const Status status = DeserializeSubmap(bytes).status();
  EXPECT_EQ(status.code(), StatusCode::kDataLoss);
  EXPECT_NE(status.message().find("submap: CRC mismatch"), std::string::npos) << status.message();
  EXPECT_EQ(DeserializeSubmap(bytes.substr(0, 30)).status().code(), StatusCode::kDataLoss);
}

}  // namespace
}  // namespace exomap::core::pipeline
