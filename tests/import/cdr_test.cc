// CDR decoding of the messages the importer reads, in both byte orders, and on broken
// payloads: a clear error, never a crash.

#include <gtest/gtest.h>

#include "import/cdr_reader.h"
#include "import/ros_messages.h"
#include "tests/import/cdr_writer.h"

namespace exomap::import {
namespace {

using testing::CdrWriter;

std::string ImagePayload(bool big_endian, const std::string& encoding, uint32_t w, uint32_t h,
                         uint32_t step, const std::string& data) {
  CdrWriter c(big_endian);
  c.Header(1403715273, 262142976, "cam0");
  c.U32(h);
  c.U32(w);
  c.String(encoding);
  c.U8(0);
  c.U32(step);
  c.Bytes(data);
  return c.Payload();
}

TEST(CdrImage, DecodesBothByteOrders) {
  for (bool be : {false, true}) {
    SCOPED_TRACE(be ? "big endian" : "little endian");
    auto image = DecodeImage(ImagePayload(be, "mono8", 3, 2, 3, "abcdef"));
    ASSERT_TRUE(image.ok()) << image.status().ToString();
    EXPECT_EQ(image->header.frame_id, "cam0");
    EXPECT_EQ(image->header.StampNs(), 1403715273262142976);
    EXPECT_EQ(image->width, 3u);
    EXPECT_EQ(image->height, 2u);
    EXPECT_EQ(image->encoding, "mono8");
    EXPECT_EQ(image->data, "abcdef");
  }
}

TEST(CdrImage, RefusesUnknownEncapsulation) {
  std::string payload = ImagePayload(false, "mono8", 1, 1, 1, "a");
  payload[1] = 0x03;  // PL_CDR_LE
  auto image = DecodeImage(payload);
  ASSERT_FALSE(image.ok());
  EXPECT_NE(image.status().message().find("unknown encoding"), std::string::npos)
      << image.status().ToString();
}

TEST(CdrImage, EveryTruncationIsAnErrorNamingAField) {
  const std::string payload = ImagePayload(false, "rgb8", 2, 2, 6, std::string(12, 'x'));
  for (size_t n = 0; n < payload.size(); ++n) {
    auto image = DecodeImage(payload.substr(0, n));
    ASSERT_FALSE(image.ok()) << "cut at " << n;
    EXPECT_NE(image.status().message().find("CDR"), std::string::npos);
  }
  EXPECT_TRUE(DecodeImage(payload).ok());
}

TEST(CdrImage, RefusesBadLengths) {
  // data shorter than step * height
  auto short_data = DecodeImage(ImagePayload(false, "mono8", 4, 4, 4, "abcd"));
  ASSERT_FALSE(short_data.ok());
  EXPECT_NE(short_data.status().message().find("step 4 x height 4"), std::string::npos)
      << short_data.status().ToString();
  // a string length far past the end
  CdrWriter c;
  c.Header(0, 0, "");
  c.U32(1);
  c.U32(1);
  c.U32(0xFFFFFFF0u);  // encoding length
  auto huge = DecodeImage(c.Payload());
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.status().message().find("encoding"), std::string::npos)
      << huge.status().ToString();
  // a string without its NUL terminator
  std::string payload = ImagePayload(false, "mono8", 1, 1, 1, "a");
  payload[4 + 12 + 4] = 'X';  // frame_id "cam0\0": overwrite the NUL
  auto no_nul = DecodeImage(payload);
  ASSERT_FALSE(no_nul.ok());
  EXPECT_NE(no_nul.status().message().find("NUL"), std::string::npos) << no_nul.status().ToString();
}

TEST(CdrOdometry, DecodesPoseAndCovarianceWithEightByteAlignment) {
  CdrWriter c;
  c.Header(5, 6, "odom");  // 4 + 4 + 4 + "odom\0" = 17 bytes: the doubles need padding
  c.String("base_link");
  for (double v : {1.0, 2.0, 3.0}) c.F64(v);
  for (double v : {0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)}) c.F64(v);
  for (int i = 0; i < 36; ++i) c.F64(i % 7 == 0 ? 0.01 * (i / 7 + 1) : 0);
  for (int i = 0; i < 6 + 36; ++i) c.F64(0);
  auto odom = DecodeOdometry(c.Payload());
  ASSERT_TRUE(odom.ok()) << odom.status().ToString();
  EXPECT_EQ(odom->header.frame_id, "odom");
  EXPECT_EQ(odom->child_frame_id, "base_link");
  EXPECT_EQ(odom->pose.translation, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(odom->pose.rotation.z(), std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(odom->pose_covariance[0], 0.01);
  EXPECT_DOUBLE_EQ(odom->pose_covariance[35], 0.06);
  // The twist is part of the message: without it the payload is truncated.
  std::string cut = c.Payload();
  cut.resize(cut.size() - 8);
  EXPECT_FALSE(DecodeOdometry(cut).ok());
}

TEST(CdrTfMessage, DecodesEveryTransformAndRefusesAHugeCount) {
  CdrWriter c(true);
  c.U32(2);
  for (int i = 0; i < 2; ++i) {
    c.Header(i, 0, "world");
    c.String(i == 0 ? "imu" : "cam0");
    for (double v : {0.5 * i, 0.0, 0.0}) c.F64(v);
    for (double v : {0.0, 0.0, 0.0, 2.0}) c.F64(v);  // normalised on reading
  }
  auto tf = DecodeTfMessage(c.Payload());
  ASSERT_TRUE(tf.ok()) << tf.status().ToString();
  ASSERT_EQ(tf->transforms.size(), 2u);
  EXPECT_EQ(tf->transforms[1].child_frame_id, "cam0");
  EXPECT_DOUBLE_EQ(tf->transforms[1].transform.translation.x(), 0.5);
  EXPECT_DOUBLE_EQ(tf->transforms[1].transform.rotation.w(), 1.0);

  CdrWriter bad;
  bad.U32(100000000);
  auto huge = DecodeTfMessage(bad.Payload());
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.status().message().find("transforms"), std::string::npos);
}

TEST(CdrCameraInfoAndImu, Decode) {
  CdrWriter c;
  c.Header(1, 2, "cam0");
  c.U32(480);
  c.U32(752);
  c.String("plumb_bob");
  c.U32(5);
  for (double d : {-0.28, 0.07, 0.0002, 0.00002, 0.0}) c.F64(d);
  for (double k : {458.6, 0.0, 367.2, 0.0, 457.3, 248.4, 0.0, 0.0, 1.0}) c.F64(k);
  for (int i = 0; i < 9 + 12; ++i) c.F64(i % 4 == 0 ? 1 : 0);
  for (int i = 0; i < 6; ++i) c.U32(0);
  c.U8(0);
  auto info = DecodeCameraInfo(c.Payload());
  ASSERT_TRUE(info.ok()) << info.status().ToString();
  EXPECT_EQ(info->distortion_model, "plumb_bob");
  ASSERT_EQ(info->d.size(), 5u);
  EXPECT_DOUBLE_EQ(info->k[0], 458.6);
  EXPECT_DOUBLE_EQ(info->k[5], 248.4);

  CdrWriter imu;
  imu.Header(1, 2, "imu4");
  for (int i = 0; i < 4 + 9 + 3 + 9; ++i) imu.F64(0);
  for (double a : {0.1, 0.2, 9.8}) imu.F64(a);
  for (int i = 0; i < 9; ++i) imu.F64(0);
  auto m = DecodeImu(imu.Payload());
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->linear_acceleration, Eigen::Vector3d(0.1, 0.2, 9.8));
  EXPECT_DOUBLE_EQ(m->orientation.w(), 1.0);  // all-zero orientation: "unknown", identity
}

}  // namespace
}  // namespace exomap::import
