#include "api/session_convert.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "client/bundle/synthetic_bundle.h"

namespace exomap::api {
namespace {

using ::testing::HasSubstr;

TEST(SessionConvertTest, HeaderRoundTripsExactly) {
  core::Session session = client::MakeSyntheticSession({});
  session.header.edges.at(0).kind = core::EdgeKind::kInterSession;
  session.header.edges.at(0).information(1, 2) = session.header.edges.at(0).information(2, 1) = 0.25;
  v1::SessionHeader proto;
  ToProto(session.header, &proto);
  auto back = FromProto(proto);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(*back, session.header);
}

TEST(SessionConvertTest, KeyframeRoundTripsExactly) {
  core::Session session = client::MakeSyntheticSession({});
  core::Keyframe keyframe = session.keyframes.at(1);
  keyframe.right_png = keyframe.color_png;
  v1::Keyframe proto;
  ToProto(keyframe, &proto);
  EXPECT_EQ(proto.cloud_xyz().size(), keyframe.cloud.size() * 12);
  auto back = FromProto(proto);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, keyframe);
}

TEST(SessionConvertTest, SummaryRoundTrips) {
  core::SessionSummary s;
  s.id = "a";
  s.name = "walk";
  s.state = core::SessionState::kDisconnected;
  s.reason = "no inter-session match";
  s.vertex_count = 3;
  s.upload_seq = 9;
  v1::SessionSummary proto;
  ToProto(s, &proto);
  auto back = FromProto(proto);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->state, core::SessionState::kDisconnected);
  EXPECT_EQ(back->reason, s.reason);
  EXPECT_EQ(back->upload_seq, 9);
}

TEST(SessionConvertTest, UnrepresentableMessagesAreRefused) {
  v1::SessionHeader header;
  EXPECT_THAT(FromProto(header).status().message(), HasSubstr("camera"));
  core::Session session = client::MakeSyntheticSession({});
  ToProto(session.header, &header);
  header.mutable_vertices(0)->clear_t_m_b();
  EXPECT_THAT(FromProto(header).status().message(), HasSubstr("no t_m_b"));
}

}  // namespace
}  // namespace exomap::api
