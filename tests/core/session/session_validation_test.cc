#include "core/session/session_validation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <opencv2/imgcodecs.hpp>

namespace exomap::core {
namespace {

using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kWidth = 32, kHeight = 24;

std::string Png(int width, int height, int type) {
  cv::Mat image(height, width, type);
  cv::randu(image, 0, 255);
  std::vector<uchar> bytes;
  cv::imencode(".png", image, bytes);
  return std::string(bytes.begin(), bytes.end());
}

// A valid session: three vertices in a line, two odometry edges and one loop.
Session ValidSession() {
  Session s;
  SessionHeader& h = s.header;
  h.id = "123e4567-e89b-12d3-a456-426614174000";
  h.name = "walk";
  h.device = "exo-1";
  h.camera.width = kWidth;
  h.camera.height = kHeight;
  h.camera.fx = h.camera.fy = 30;
  h.camera.cx = 16;
  h.camera.cy = 12;
  for (int i = 0; i < 3; ++i) {
    Vertex v;
    v.id = 10 + i;
    v.timestamp = i;
    v.T_m_b.translation = Eigen::Vector3d(i, 0, 0);
    v.label = "corridor";
    h.vertices.push_back(v);
    Keyframe k;
    k.vertex_id = v.id;
    k.color_png = Png(kWidth, kHeight, CV_8UC3);
    k.depth_png = Png(kWidth, kHeight, CV_16UC1);
    k.cloud = {{1, 2, 3}, {0, 0, 1}};
    s.keyframes.push_back(k);
  }
  for (auto [from, to] : {std::pair{10, 11}, std::pair{11, 12}, std::pair{10, 12}}) {
    Edge e;
    e.from = from;
    e.to = to;
    e.T_from_to.translation = Eigen::Vector3d(to - from, 0, 0);
    e.information = Matrix6d::Identity() * 100;
    e.kind = to - from == 1 ? EdgeKind::kOdometry : EdgeKind::kLoop;
    h.edges.push_back(e);
  }
  return s;
}

// Applies `edit` to a valid session and expects ValidateSession to fail with `code` and a
// message containing `expected`.
void ExpectRejected(const std::function<void(Session&)>& edit, const std::string& expected,
                    StatusCode code = StatusCode::kInvalidArgument) {
  Session s = ValidSession();
  edit(s);
  Status status = ValidateSession(s);
  EXPECT_EQ(status.code(), code) << status.ToString();
  EXPECT_THAT(status.message(), HasSubstr(expected));
}

TEST(SessionValidationTest, ValidSessionPasses) {
  Session s = ValidSession();
  EXPECT_TRUE(ValidateSession(s).ok()) << ValidateSession(s).ToString();
  s.header.camera.stereo_baseline = 0.12;
  s.keyframes[1].right_png = Png(kWidth, kHeight, CV_8UC1);
  s.header.vertices[2].label = "";  // unknown place
  EXPECT_TRUE(ValidateSession(s).ok()) << ValidateSession(s).ToString();
}

TEST(SessionValidationTest, IdMustBeUuid) {
  EXPECT_TRUE(IsUuid("123E4567-e89b-12d3-a456-426614174000"));
  ExpectRejected([](Session& s) { s.header.id = "walk-42"; }, "must be a UUID");
  ExpectRejected([](Session& s) { s.header.id = "123e4567-e89b-12d3-a456-42661417400g"; },
                 "must be a UUID");
  ExpectRejected([](Session& s) { s.header.id = "123e4567e-89b-12d3-a456-426614174000"; },
                 "must be a UUID");
}

TEST(SessionValidationTest, CalibrationSizes) {
  ExpectRejected([](Session& s) { s.header.camera.width = 0; }, "must be positive");
  ExpectRejected([](Session& s) { s.header.camera.height = -3; }, "must be positive");
  ExpectRejected([](Session& s) { s.header.camera.width = 100000; },
                 "image size 100000x24 exceeds the limit", StatusCode::kResourceExhausted);
}

TEST(SessionValidationTest, CalibrationIntrinsics) {
  ExpectRejected([](Session& s) { s.header.camera.fx = 0; }, "focal lengths");
  ExpectRejected([](Session& s) { s.header.camera.fy = kNaN; }, "focal lengths");
  ExpectRejected([](Session& s) { s.header.camera.cx = INFINITY; }, "principal point");
  ExpectRejected([](Session& s) { s.header.camera.depth_scale = 0; }, "depth_scale");
  ExpectRejected([](Session& s) { s.header.camera.stereo_baseline = -0.1; }, "stereo_baseline");
}

TEST(SessionValidationTest, CameraMountingMustBeARotation) {
  ExpectRejected([](Session& s) { s.header.camera.T_base_camera.rotation.coeffs() << 0, 0, 0, 2; },
                 "camera T_base_camera: quaternion norm 2 is not 1");
  ExpectRejected([](Session& s) { s.header.camera.T_base_camera.translation.x() = kNaN; },
                 "camera T_base_camera: translation is not finite");
}

TEST(SessionValidationTest, NeedsVertices) {
  ExpectRejected(
      [](Session& s) {
        s.header.vertices.clear();
        s.header.edges.clear();
      },
      "no vertices");
  Session s = ValidSession();
  UploadLimits limits;
  limits.max_vertices = 2;
  Status status = ValidateSessionHeader(s.header, limits);
  EXPECT_EQ(status.code(), StatusCode::kResourceExhausted);
  EXPECT_THAT(status.message(), HasSubstr("3 vertices exceed the limit of 2"));
}

TEST(SessionValidationTest, VertexIdsUnique) {
  ExpectRejected([](Session& s) { s.header.vertices[2].id = 10; },
                 "vertex 10: duplicate vertex id");
}

TEST(SessionValidationTest, VertexValuesFinite) {
  ExpectRejected([](Session& s) { s.header.vertices[1].timestamp = kNaN; },
                 "vertex 11: timestamp is not finite");
  ExpectRejected([](Session& s) { s.header.vertices[1].T_m_b.translation.y() = INFINITY; },
                 "vertex 11: translation is not finite");
  ExpectRejected([](Session& s) { s.header.vertices[1].T_m_b.rotation.w() = kNaN; },
                 "vertex 11: quaternion is not finite");
}

TEST(SessionValidationTest, VertexQuaternionUnit) {
  ExpectRejected([](Session& s) { s.header.vertices[0].T_m_b.rotation.coeffs() << 0, 0, 0, 1.2; },
                 "vertex 10: quaternion norm 1.2 is not 1");
  // Within 1e-3 of unit norm is accepted (text files round).
  Session s = ValidSession();
  s.header.vertices[0].T_m_b.rotation.coeffs() << 0, 0, 0, 1.0005;
  EXPECT_TRUE(ValidateSessionHeader(s.header).ok());
}

TEST(SessionValidationTest, LabelsLowerCaseSafeCharacters) {
  ExpectRejected([](Session& s) { s.header.vertices[0].label = "Corridor"; },
                 "vertex 10: label 'Corridor'");
  ExpectRejected([](Session& s) { s.header.vertices[0].label = "office 2"; }, "[a-z0-9_-]");
  ExpectRejected([](Session& s) { s.header.vertices[0].label = std::string(65, 'a'); },
                 "at most 64");
  EXPECT_TRUE(IsValidPlaceLabel("lab-2_east"));
}

TEST(SessionValidationTest, EdgeEndsMustBeKnownAndDistinct) {
  ExpectRejected([](Session& s) { s.header.edges[1].to = 99; }, "edge 11 -> 99: unknown vertex 99");
  ExpectRejected([](Session& s) { s.header.edges[1].from = -4; },
                 "edge -4 -> 12: unknown vertex -4");
  ExpectRejected([](Session& s) { s.header.edges[2].to = 10; }, "edge 10 -> 10: an edge must join");
}

// The reproduction of a wedged daemon: 1000 m added to one odometry edge of a walk. It
// must be refused at upload, naming the edge and the limit, before any merge sizes the map
// after it; a walk at a brisk 1.4 m/s or with an equal-timestamp neighbour stays valid.
TEST(SessionValidationTest, ImplausibleWalkRefusedNamingTheEdgeAndTheLimit) {
  ExpectRejected(
      [](Session& s) { s.header.edges[0].T_from_to.translation += Eigen::Vector3d(1000, 1000, 0); },
      "edge 10 -> 11: is 1414.9 m long, more than upload_limits.max_extent_m");
  ExpectRejected([](Session& s) { s.header.edges[1].T_from_to.translation.x() = 300; },
                 "edge 11 -> 12: moves 300.0 m in 1 s, faster than upload_limits.max_speed_mps");
  ExpectRejected([](Session& s) { s.header.vertices[2].T_m_b.translation.y() = 1500; },
                 "vertices span 1500.0 m, more than upload_limits.max_extent_m");
  Session long_walk = ValidSession();  // 800 m in 2000 s: plausible, but over a 500 m bound
  for (Vertex& v : long_walk.header.vertices) {
    v.T_m_b.translation.x() *= 400;
    v.timestamp *= 1000;
  }
  for (Edge& e : long_walk.header.edges) e.T_from_to.translation.x() *= 400;
  EXPECT_TRUE(ValidateSession(long_walk).ok()) << ValidateSession(long_walk).ToString();
  UploadLimits short_walks;
  short_walks.max_path_length_m = 500;
  const Status too_long = ValidateSession(long_walk, short_walks);
  EXPECT_EQ(too_long.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(too_long.message(), HasSubstr("path is 800.0 m long, more than "
                                            "upload_limits.max_path_length_m (500.0 m)"));

  Session brisk = ValidSession();
  brisk.header.edges[0].T_from_to.translation.x() = 1.4 * 1 + 0.5;  // within speed + slack
  EXPECT_TRUE(ValidateSession(brisk).ok()) << ValidateSession(brisk).ToString();
  Session same_time = ValidSession();
  same_time.header.vertices[1].timestamp = same_time.header.vertices[0].timestamp;
  EXPECT_TRUE(ValidateSession(same_time).ok()) << "1 m between equal timestamps is jitter";
}

TEST(SessionValidationTest, EdgePoseFiniteAndUnit) {
  ExpectRejected([](Session& s) { s.header.edges[0].T_from_to.translation.z() = kNaN; },
                 "edge 10 -> 11: translation is not finite");
  ExpectRejected(
      [](Session& s) { s.header.edges[0].T_from_to.rotation.coeffs() << 0.5, 0, 0, 0.5; },
      "edge 10 -> 11: quaternion norm 0.707107 is not 1");
}

TEST(SessionValidationTest, InformationSymmetricPositiveDefinite) {
  ExpectRejected([](Session& s) { s.header.edges[0].information(0, 3) = 1; },
                 "edge 10 -> 11: information matrix is not symmetric");
  ExpectRejected([](Session& s) { s.header.edges[0].information(4, 4) = -1; },
                 "edge 10 -> 11: information matrix is not positive definite");
  ExpectRejected([](Session& s) { s.header.edges[0].information.setZero(); },
                 "not positive definite");
  ExpectRejected([](Session& s) { s.header.edges[0].information(2, 2) = kNaN; },
                 "information matrix is not finite");
  // Asymmetry far below 1e-6 of the largest entry is rounding, not an error.
  Session s = ValidSession();
  s.header.edges[0].information(0, 1) = 1e-6;
  s.header.edges[0].information(1, 0) = 1.00001e-6;
  EXPECT_TRUE(ValidateSessionHeader(s.header).ok());
}

TEST(SessionValidationTest, EdgeKindKnown) {
  ExpectRejected([](Session& s) { s.header.edges[0].kind = static_cast<EdgeKind>(7); },
                 "edge 10 -> 11: unknown edge kind 7");
}

TEST(SessionValidationTest, OneKeyframePerVertex) {
  ExpectRejected([](Session& s) { s.keyframes.pop_back(); }, "vertex 12: no keyframe");
  ExpectRejected([](Session& s) { s.keyframes.push_back(s.keyframes[0]); },
                 "keyframe 10: duplicate keyframe");
  ExpectRejected([](Session& s) { s.keyframes[1].vertex_id = 77; },
                 "keyframe 77: there is no such vertex");
}

TEST(SessionValidationTest, ImagesMustMatchCalibration) {
  ExpectRejected([](Session& s) { s.keyframes[0].color_png = Png(kWidth + 1, kHeight, CV_8UC3); },
                 "keyframe 10: color.png: image size 33x24 does not match the calibration 32x24");
  ExpectRejected([](Session& s) { s.keyframes[2].depth_png = Png(kWidth, 10, CV_16UC1); },
                 "keyframe 12: depth.png: image size 32x10 does not match");
}

TEST(SessionValidationTest, ImageTypes) {
  ExpectRejected([](Session& s) { s.keyframes[1].depth_png = Png(kWidth, kHeight, CV_8UC1); },
                 "keyframe 11: depth.png: is 8-bit grey, must be 16-bit single channel");
  ExpectRejected([](Session& s) { s.keyframes[1].depth_png = Png(kWidth, kHeight, CV_16UC3); },
                 "depth.png: is 16-bit RGB, must be 16-bit single channel");
  ExpectRejected([](Session& s) { s.keyframes[1].color_png = Png(kWidth, kHeight, CV_16UC3); },
                 "color.png: is 16-bit RGB, must be 8-bit grey, RGB or RGBA");
  ExpectRejected([](Session& s) { s.keyframes[1].color_png.clear(); },
                 "keyframe 11: color.png: is empty");
  ExpectRejected(
      [](Session& s) {
        s.keyframes[1].color_png =
            "GIF89a not a png at all......."
            "...........";
      },
      "color.png: is not a PNG file");
}

TEST(SessionValidationTest, HugePngRefusedFromHeaderAlone) {
  // A 100000 x 100000 PNG header with no image data: refused before any decoding.
  Session s = ValidSession();
  std::string png = s.keyframes[0].color_png;
  for (int k = 0; k < 2; ++k) {
    const uint32_t big = 100000;
    for (int b = 0; b < 4; ++b) png[16 + 4 * k + b] = char((big >> (24 - 8 * b)) & 0xff);
  }
  png.resize(60);
  s.keyframes[0].color_png = png;
  Status status = ValidateSession(s);
  EXPECT_EQ(status.code(), StatusCode::kResourceExhausted);
  EXPECT_THAT(status.message(), HasSubstr("color.png: image size 100000x100000 exceeds"));
}

TEST(SessionValidationTest, CorruptPngIsAnError) {
  ExpectRejected(
      [](Session& s) {
        std::string& png = s.keyframes[0].depth_png;
        png.resize(png.size() / 2);  // header intact, image data cut
      },
      "keyframe 10: depth.png: is not a valid PNG");
  ExpectRejected(
      [](Session& s) {
        std::string& png = s.keyframes[0].color_png;
        for (size_t i = 60; i < png.size() - 20; i += 7) png[i] = char(png[i] ^ 0x5a);
      },
      "keyframe 10: color.png: is not a valid PNG");
}

TEST(SessionValidationTest, RightImage) {
  ExpectRejected([](Session& s) { s.keyframes[0].right_png = Png(kWidth, kHeight, CV_8UC1); },
                 "right.png is present but the camera's stereo_baseline is 0");
  ExpectRejected(
      [](Session& s) {
        s.header.camera.stereo_baseline = 0.1;
        s.keyframes[0].right_png = Png(kWidth / 2, kHeight, CV_8UC1);
      },
      "keyframe 10: right.png: image size 16x24 does not match");
}

TEST(SessionValidationTest, CloudFiniteAndBounded) {
  ExpectRejected([](Session& s) { s.keyframes[2].cloud[1].y() = NAN; },
                 "keyframe 12: cloud point 1 is not finite");
  Session s = ValidSession();
  UploadLimits limits;
  limits.max_cloud_points = 1;
  Status status = ValidateKeyframe(s.keyframes[0], s.header.camera, limits);
  EXPECT_EQ(status.code(), StatusCode::kResourceExhausted);
  EXPECT_THAT(status.message(), HasSubstr("cloud has 2 points, more than the limit of 1"));
}

}  // namespace
}  // namespace exomap::core
