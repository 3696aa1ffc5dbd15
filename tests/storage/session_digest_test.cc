// The digest decides whether a retried upload is the same upload: it must ignore keyframe
// arrival order and notice any change of content.

#include "storage/session_digest.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/storage/store_test_util.h"

namespace exomap::storage {
namespace {

TEST(SessionDigestTest, IsHexSha256AndIgnoresKeyframeOrder) {
  const core::Session s = testing::MakeSession(testing::SessionId(1), 5, 200, 20, 1);
  const std::string digest = SessionDigest(s);
  ASSERT_EQ(digest.size(), 64u);
  EXPECT_EQ(digest.find_first_not_of("0123456789abcdef"), std::string::npos);
  core::Session shuffled = s;
  std::reverse(shuffled.keyframes.begin(), shuffled.keyframes.end());
  std::swap(shuffled.keyframes[0], shuffled.keyframes[2]);
  EXPECT_EQ(SessionDigest(shuffled), digest);
}

TEST(SessionDigestTest, FedAKeyframeAtATimeInVertexOrderItIsTheWholeSessionsDigest) {
  core::Session s = testing::MakeSession(testing::SessionId(1), 5, 200, 20, 1);
  std::reverse(s.keyframes.begin(), s.keyframes.end());
  std::vector<core::Keyframe> sorted = s.keyframes;
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.vertex_id < b.vertex_id; });
  SessionDigester digester(s.header, sorted.size());
  for (const core::Keyframe& k : sorted) digester.Add(k);
  EXPECT_EQ(digester.Finish(), SessionDigest(s));
}

TEST(SessionDigestTest, ChangesWithAnyContent) {
  const core::Session s = testing::MakeSession(testing::SessionId(1), 3, 200, 20, 1);
  const std::string digest = SessionDigest(s);
  std::vector<core::Session> changed(8, s);
  changed[0].header.name += "x";
  changed[1].header.camera.fx += 1e-9;
  changed[2].header.vertices[1].label = "stairs";
  changed[3].header.edges[0].information(5, 5) += 1.0;
  changed[4].keyframes[1].color_png[10] ^= 1;
  changed[5].keyframes[2].cloud[3].x() += 1e-3f;
  changed[6].keyframes[0].right_png = "right";
  // Moving bytes between two fields must change the digest (fields are length-prefixed).
  changed[7].header.name = s.header.name + s.header.device.substr(0, 1);
  changed[7].header.device = s.header.device.substr(1);
  for (size_t i = 0; i < changed.size(); ++i) {
    EXPECT_NE(SessionDigest(changed[i]), digest) << "change " << i;
  }
}

}  // namespace
}  // namespace exomap::storage
