// Malformed uploads against a real exomapd: each gets INVALID_ARGUMENT (or
// RESOURCE_EXHAUSTED) with a message naming the problem, the store stays empty, and the
// daemon keeps serving.

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>

#include "api/session_convert.h"
#include "client/bundle/synthetic_bundle.h"
#include "client/exomap_client.h"
#include "exomap/v1/session_service.grpc.pb.h"
#include "tests/integration/daemon_process.h"

namespace exomap::testing {
namespace {

using Requests = std::vector<v1::UploadSessionRequest>;
using ::testing::HasSubstr;

Requests ToRequests(const core::Session& session) {
  Requests requests(1);
  api::ToProto(session.header, requests[0].mutable_header());
  for (const core::Keyframe& k : session.keyframes) {
    requests.emplace_back();
    api::ToProto(k, requests.back().mutable_keyframe());
  }
  return requests;
}

std::string Png(const cv::Mat& image) {
  std::vector<uchar> bytes;
  cv::imencode(".png", image, bytes);
  return std::string(bytes.begin(), bytes.end());
}

// A PNG whose header claims 100000 x 100000 pixels (and has no real image data).
std::string HugePngHeader() {
  std::string png = Png(cv::Mat(2, 2, CV_8UC3, cv::Scalar(1, 2, 3)));
  const unsigned char size[8] = {0, 1, 0x86, 0xA0, 0, 1, 0x86, 0xA0};  // 100000, 100000
  png.replace(16, 8, reinterpret_cast<const char*>(size), 8);
  return png;
}

struct Case {
  std::string name;
  std::function<void(core::Session&)> edit_session;  // applied before conversion
  std::function<void(Requests&)> edit_stream;        // applied after conversion
  grpc::StatusCode code = grpc::StatusCode::INVALID_ARGUMENT;
  std::string message;  // must appear in the status message
};

std::vector<Case> Cases() {
  using S = core::Session;
  auto vertex = [](S& s, int i) -> core::Vertex& { return s.header.vertices.at(i); };
  return {
      {"bad uuid", [](S& s) { s.header.id = "walk-1"; }, {}, grpc::StatusCode::INVALID_ARGUMENT,
       "must be a UUID"},
      {"zero width", [](S& s) { s.header.camera.width = 0; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "must be positive"},
      {"negative focal length", [](S& s) { s.header.camera.fx = -1; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "focal lengths"},
      {"zero depth scale", [](S& s) { s.header.camera.depth_scale = 0; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "depth_scale"},
      {"nan pose", [&](S& s) { vertex(s, 2).T_m_b.translation.x() = NAN; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "translation is not finite"},
      {"non-unit quaternion",
       [&](S& s) { vertex(s, 1).T_m_b.rotation = Eigen::Quaterniond(1.2, 0, 0, 0); }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "quaternion norm 1.2"},
      {"duplicate vertex id", [&](S& s) { vertex(s, 1).id = vertex(s, 0).id; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "duplicate vertex id"},
      {"edge to unknown vertex", [](S& s) { s.header.edges.at(0).to = 99; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "unknown vertex 99"},
      {"self edge", [](S& s) { s.header.edges.at(0).to = s.header.edges.at(0).from; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "two different vertices"},
      // The reproduction that once wedged the daemon (bad_alloc sizing the map after it).
      {"odometry edge 1000 m off",
       [](S& s) { s.header.edges.at(0).T_from_to.translation += Eigen::Vector3d(1000, 1000, 0); },
       {}, grpc::StatusCode::INVALID_ARGUMENT, "upload_limits.max_extent_m"},
      {"odometry edge 300 m off",
       [](S& s) { s.header.edges.at(0).T_from_to.translation.x() += 300; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "faster than upload_limits.max_speed_mps"},
      {"asymmetric information", [](S& s) { s.header.edges.at(0).information(0, 1) = 5; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "not symmetric"},
      {"information not positive definite",
       [](S& s) { s.header.edges.at(0).information(3, 3) = -1; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "not positive definite"},
      {"information of 35 values", {},
       [](Requests& r) { r[0].mutable_header()->mutable_edges(0)->mutable_information()->RemoveLast(); },
       grpc::StatusCode::INVALID_ARGUMENT, "must have 36"},
      {"edge kind unset", {},
       [](Requests& r) { r[0].mutable_header()->mutable_edges(0)->set_kind(v1::EDGE_KIND_UNSPECIFIED); },
       grpc::StatusCode::INVALID_ARGUMENT, "kind is not set"},
      {"bad label", [&](S& s) { vertex(s, 0).label = "Meeting Room!"; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "label"},
      {"no vertices", [](S& s) { s.header.vertices.clear(); s.header.edges.clear(); s.keyframes.clear(); },
       {}, grpc::StatusCode::INVALID_ARGUMENT, "no vertices"},
      {"colour is not a png", [](S& s) { s.keyframes.at(0).color_png = "GIF89a..."; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "not a PNG"},
      {"colour of the wrong size",
       [](S& s) { s.keyframes.at(1).color_png = Png(cv::Mat(10, 10, CV_8UC3, cv::Scalar(9))); },
       {}, grpc::StatusCode::INVALID_ARGUMENT, "does not match the calibration"},
      {"huge image", [](S& s) { s.keyframes.at(0).color_png = HugePngHeader(); }, {},
       grpc::StatusCode::RESOURCE_EXHAUSTED, "exceeds the limit"},
      {"8-bit depth",
       [](S& s) {
         const auto& c = s.header.camera;
         s.keyframes.at(0).depth_png = Png(cv::Mat(c.height, c.width, CV_8UC1, cv::Scalar(7)));
       },
       {}, grpc::StatusCode::INVALID_ARGUMENT, "must be 16-bit"},
      {"right image without stereo baseline",
       [](S& s) { s.keyframes.at(0).right_png = s.keyframes.at(0).color_png; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "stereo_baseline"},
      {"nan cloud point", [](S& s) { s.keyframes.at(2).cloud.at(0).y() = NAN; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "cloud point 0 is not finite"},
      {"missing keyframe", [](S& s) { s.keyframes.pop_back(); }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "no keyframe"},
      {"keyframe of unknown vertex", [](S& s) { s.keyframes.at(0).vertex_id = 12345; }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "unknown vertex 12345"},
      {"keyframe sent twice", [](S& s) { s.keyframes.push_back(s.keyframes.at(0)); }, {},
       grpc::StatusCode::INVALID_ARGUMENT, "sent twice"},
      {"cloud bytes not xyz triples", {},
       [](Requests& r) { r[1].mutable_keyframe()->mutable_cloud_xyz()->append("abcde"); },
       grpc::StatusCode::INVALID_ARGUMENT, "float32 x, y, z"},
      {"keyframe before header", {}, [](Requests& r) { std::swap(r[0], r[1]); },
       grpc::StatusCode::INVALID_ARGUMENT, "first message"},
      {"second header", {}, [](Requests& r) { r.push_back(r[0]); },
       grpc::StatusCode::INVALID_ARGUMENT, "second session header"},
      {"empty message", {}, [](Requests& r) { r.insert(r.begin() + 1, v1::UploadSessionRequest()); },
       grpc::StatusCode::INVALID_ARGUMENT, "neither header nor keyframe"},
      {"empty stream", {}, [](Requests& r) { r.clear(); }, grpc::StatusCode::INVALID_ARGUMENT,
       "empty"},
      {"message over max_message_bytes", {},
       [](Requests& r) { r[1].mutable_keyframe()->mutable_cloud_xyz()->assign(5 << 20, '\0'); },
       grpc::StatusCode::RESOURCE_EXHAUSTED, ""},
      {"upload over max_upload_bytes",
       [](S& s) {
         for (core::Keyframe& k : s.keyframes) k.cloud.assign(250000, Eigen::Vector3f(1, 2, 3));
       },
       {}, grpc::StatusCode::RESOURCE_EXHAUSTED, "max_upload_bytes"},
  };
}

class MalformedUploadTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto config = dir_.path() / "exomapd.yaml";
    std::ofstream(config) << "max_message_bytes: 4194304\nmax_upload_bytes: 8388608\n";
    ASSERT_TRUE(daemon_.Start(dir_.path() / "exomap.db", {"--config", config.string()}))
        << daemon_.error();
    channel_ = grpc::CreateChannel(daemon_.address(), grpc::InsecureChannelCredentials());
  }

  grpc::Status Send(const Requests& requests) {
    auto stub = v1::SessionService::NewStub(channel_);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
    v1::UploadSessionResponse response;
    auto writer = stub->UploadSession(&context, &response);
    for (const auto& r : requests) {
      if (!writer->Write(r)) break;
    }
    writer->WritesDone();
    return writer->Finish();
  }

  TempDir dir_;
  DaemonProcess daemon_;
  std::shared_ptr<grpc::Channel> channel_;
};

TEST_F(MalformedUploadTest, EachIsRefusedClearlyAndChangesNothing) {
  client::SyntheticSessionOptions options;
  options.keyframes = 5;
  const core::Session valid = client::MakeSyntheticSession(options);
  client::ExomapClient client(daemon_.address());
  const std::vector<Case> cases = Cases();
  ASSERT_GE(cases.size(), 20u);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    core::Session session = valid;
    if (c.edit_session) c.edit_session(session);
    Requests requests = ToRequests(session);
    if (c.edit_stream) c.edit_stream(requests);
    grpc::Status status = Send(requests);
    EXPECT_EQ(status.error_code(), c.code) << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(c.message));
    auto listed = client.ListSessions();
    ASSERT_TRUE(listed.ok()) << "daemon stopped answering after: " << c.name;
    EXPECT_TRUE(listed->empty()) << "a malformed upload left a session behind";
    auto serving = client.IsServing();
    ASSERT_TRUE(serving.ok() && *serving);
  }
  // And a valid upload still goes through afterwards.
  EXPECT_TRUE(Send(ToRequests(valid)).ok());
  auto listed = client.ListSessions();
  ASSERT_TRUE(listed.ok());
  EXPECT_EQ(listed->size(), 1u);
}

}  // namespace
}  // namespace exomap::testing
