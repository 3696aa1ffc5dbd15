#include "client/bundle/bundle.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "client/bundle/synthetic_bundle.h"
#include "core/io/ply.h"
#include "core/session/session_validation.h"

namespace exomap::client {
namespace {

namespace fs = std::filesystem;
using core::StatusCode;
using ::testing::HasSubstr;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

// Replaces the 1-based line `line_no` of a text file.
void SetLine(const fs::path& path, int line_no, const std::string& text) {
  std::vector<std::string> lines = Lines(ReadText(path));
  ASSERT_LE(line_no, static_cast<int>(lines.size()));
  lines[line_no - 1] = text;
  WriteText(path, Join(lines));
}

// Replaces whitespace-separated token `index` (0 = the tag) of a line of graph.g2o.
void SetToken(const fs::path& path, int line_no, int index, const std::string& value) {
  std::vector<std::string> lines = Lines(ReadText(path));
  std::istringstream words(lines[line_no - 1]);
  std::vector<std::string> tokens;
  for (std::string w; words >> w;) tokens.push_back(w);
  tokens[index] = value;
  std::string line;
  for (const std::string& t : tokens) line += (line.empty() ? "" : " ") + t;
  SetLine(path, line_no, line);
}

std::string Png(int width, int height, int type) {
  cv::Mat image(height, width, type, cv::Scalar(100));
  std::vector<uchar> bytes;
  cv::imencode(".png", image, bytes);
  return std::string(bytes.begin(), bytes.end());
}

class BundleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("exomap_bundle_test_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Writes the default synthetic session to root_/name and returns the folder.
  fs::path WriteSynthetic(const std::string& name = "bundle") {
    const fs::path dir = root_ / name;
    core::Status s = WriteBundle(MakeSyntheticSession({}), dir);
    EXPECT_TRUE(s.ok()) << s.ToString();
    return dir;
  }

  fs::path root_;
};

TEST_F(BundleTest, SyntheticSessionIsValidAndTextured) {
  core::Session s = MakeSyntheticSession({});
  ASSERT_TRUE(core::ValidateSession(s).ok()) << core::ValidateSession(s).ToString();
  ASSERT_EQ(s.header.vertices.size(), 5u);
  EXPECT_EQ(s.header.edges.size(), 5u);  // 4 odometry + 1 loop
  EXPECT_EQ(s.header.edges.back().kind, core::EdgeKind::kLoop);
  EXPECT_EQ(s.header.vertices.front().label, "corridor");
  EXPECT_EQ(s.header.vertices.back().label, "office");
  EXPECT_TRUE(core::IsUuid(s.header.id));
  // ORB must find plenty of features, or the recognition stage has nothing to work on.
  cv::Mat color = cv::imdecode(
      std::vector<uchar>(s.keyframes[0].color_png.begin(), s.keyframes[0].color_png.end()),
      cv::IMREAD_GRAYSCALE);
  std::vector<cv::KeyPoint> keypoints;
  cv::ORB::create(500)->detect(color, keypoints);
  EXPECT_GT(keypoints.size(), 300u);
}

TEST_F(BundleTest, SyntheticDepthMatchesTheRoom) {
  // Keyframe 0: base at (3, 1, 1) facing +x, camera 0.1 m ahead: the wall x = 6 is 2.9 m away.
  core::Session s = MakeSyntheticSession({});
  const std::string& png = s.keyframes[0].depth_png;
  cv::Mat depth = cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_16UC1);
  EXPECT_NEAR(depth.at<uint16_t>(120, 160), 2900, 2);
  // Cloud points lie on the room's walls in the base frame: the nearest to the optical axis
  // is 3.0 m ahead of the base.
  auto off_axis = [](const Eigen::Vector3f& p) { return std::hypot(p.y(), p.z() - 0.3f); };
  const Eigen::Vector3f* best = nullptr;
  for (const auto& p : s.keyframes[0].cloud) {
    if (!best || off_axis(p) < off_axis(*best)) best = &p;
  }
  ASSERT_NE(best, nullptr);
  EXPECT_NEAR(best->x(), 3.0, 0.01);
  EXPECT_GT(s.keyframes[0].cloud.size(), 4000u);  // every 4th pixel of 320x240
}

TEST_F(BundleTest, SyntheticSessionDependsOnlyOnSeed) {
  core::Session a = MakeSyntheticSession({});
  core::Session b = MakeSyntheticSession({});
  SyntheticSessionOptions other;
  other.seed = 2;
  core::Session c = MakeSyntheticSession(other);
  EXPECT_EQ(a.header, b.header);
  EXPECT_EQ(a.keyframes, b.keyframes);
  EXPECT_NE(a.header.id, c.header.id);
  EXPECT_NE(a.keyframes[0].color_png, c.keyframes[0].color_png);
}

TEST_F(BundleTest, WriteThenReadGivesTheSameSession) {
  core::Session original = MakeSyntheticSession({});
  original.header.camera.stereo_baseline = 0.11;
  original.keyframes[2].right_png = original.keyframes[2].color_png;
  original.header.vertices[1].label = "";
  const fs::path dir = root_ / "bundle";
  ASSERT_TRUE(WriteBundle(original, dir).ok());
  core::StatusOr<core::Session> read = ReadBundle(dir);
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(read->header.id, original.header.id);
  EXPECT_EQ(read->header.name, original.header.name);
  EXPECT_EQ(read->header.device, original.header.device);
  EXPECT_EQ(read->header.started_at_ms, original.header.started_at_ms);
  EXPECT_EQ(read->header.camera, original.header.camera);
  EXPECT_EQ(read->header.vertices, original.header.vertices);
  EXPECT_EQ(read->header.edges, original.header.edges);
  ASSERT_EQ(read->keyframes.size(), original.keyframes.size());
  for (size_t i = 0; i < original.keyframes.size(); ++i) {
    EXPECT_EQ(read->keyframes[i], original.keyframes[i]) << "keyframe " << i;
  }
  EXPECT_TRUE(fs::exists(dir / "keyframes/2/right.png"));
  EXPECT_FALSE(fs::exists(dir / "keyframes/1/right.png"));
}

TEST_F(BundleTest, StartTimeIsIso8601Utc) {
  core::Session s = MakeSyntheticSession({});
  s.header.started_at_ms = 951782400123;  // a leap day, with milliseconds
  const fs::path dir = root_ / "bundle";
  ASSERT_TRUE(WriteBundle(s, dir).ok());
  EXPECT_THAT(ReadText(dir / "session.yaml"), HasSubstr("start_time: 2000-02-29T00:00:00.123Z\n"));
  core::StatusOr<core::SessionHeader> header = ReadBundleHeader(dir);
  ASSERT_TRUE(header.ok()) << header.status().ToString();
  EXPECT_EQ(header->started_at_ms, 951782400123);
  SetLine(dir / "session.yaml", 5, "start_time: 2001-02-29T00:00:00Z");  // not a leap year
  EXPECT_THAT(ReadBundleHeader(dir).status().message(), HasSubstr("is not ISO 8601 UTC"));
}

TEST_F(BundleTest, WritingIsDeterministic) {
  const fs::path a = WriteSynthetic("a"), b = WriteSynthetic("b");
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), a);
    EXPECT_EQ(ReadText(entry.path()), ReadText(b / rel)) << rel;
    ++files;
  }
  EXPECT_EQ(files, 4 + 5 * 3);  // yaml, g2o, two csv; color, depth, cloud per keyframe
}

TEST_F(BundleTest, HeaderReadsWithoutKeyframes) {
  const fs::path dir = WriteSynthetic();
  fs::remove_all(dir / "keyframes");
  core::StatusOr<core::SessionHeader> header = ReadBundleHeader(dir);
  ASSERT_TRUE(header.ok()) << header.status().ToString();
  EXPECT_EQ(header->vertices.size(), 5u);
}

TEST_F(BundleTest, OptionalFilesAndRowsMayBeAbsent) {
  const fs::path dir = WriteSynthetic();
  fs::remove(dir / "vertex_times.csv");
  WriteText(dir / "labels.csv", "vertex_id,label\n3,office\n");
  core::StatusOr<core::SessionHeader> header = ReadBundleHeader(dir);
  ASSERT_TRUE(header.ok()) << header.status().ToString();
  EXPECT_EQ(header->vertices[0].timestamp, 0.0);
  EXPECT_EQ(header->vertices[0].label, "");
  EXPECT_EQ(header->vertices[3].label, "office");
}

TEST_F(BundleTest, WriteRefusesNonEmptyFolderAndUnwritableKinds) {
  const fs::path dir = WriteSynthetic();
  EXPECT_EQ(WriteBundle(MakeSyntheticSession({}), dir).code(), StatusCode::kFailedPrecondition);
  core::Session s = MakeSyntheticSession({});
  s.header.edges[0].kind = core::EdgeKind::kInterSession;
  core::Status status = WriteBundle(s, root_ / "other");
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("edge 0 -> 1: a inter_session edge cannot be written"));
}

// One malformed bundle: an edit of a valid written bundle and what the error must say.
struct Malformed {
  std::string name;
  std::function<void(const fs::path&)> edit;
  std::vector<std::string> expected;  // substrings of the message
  StatusCode code = StatusCode::kInvalidArgument;
};

// graph.g2o of the synthetic session: vertices 0..4 on lines 1..5, then edges 0-1, 1-2,
// 2-3, 3-4 (odometry) and 0-4 (loop) on lines 6..10.
std::vector<Malformed> MalformedCases() {
  return {
      {"missing session.yaml",
       [](auto d) { fs::remove(d / "session.yaml"); },
       {"session.yaml: missing"}},
      {"missing depth",
       [](auto d) { fs::remove(d / "keyframes/3/depth.png"); },
       {"keyframes/3/depth.png: missing"}},
      {"missing cloud",
       [](auto d) { fs::remove(d / "keyframes/2/cloud.ply"); },
       {"keyframes/2/cloud.ply: missing"}},
      {"corrupt g2o line",
       [](auto d) { SetToken(d / "graph.g2o", 2, 3, "abc"); },
       {"graph.g2o:2:", "not a number: 'abc'"}},
      {"duplicate vertex",
       [](auto d) {
         WriteText(d / "graph.g2o",
                   ReadText(d / "graph.g2o") + Lines(ReadText(d / "graph.g2o"))[0] + "\n");
       },
       {"graph.g2o:11: vertex 0: duplicate vertex id (first on line 1)"}},
      {"NaN pose",
       [](auto d) { SetToken(d / "graph.g2o", 4, 2, "nan"); },
       {"graph.g2o:4: vertex 3: translation is not finite"}},
      {"non-unit quaternion",
       [](auto d) { SetToken(d / "graph.g2o", 3, 8, "1.5"); },
       {"graph.g2o:3: vertex 2: quaternion norm"}},
      {"non-PD information",
       [](auto d) { SetToken(d / "graph.g2o", 7, 10, "-5"); },
       {"graph.g2o:7: edge 1 -> 2: information matrix is not positive definite"}},
      {"unknown edge end",
       [](auto d) { SetToken(d / "graph.g2o", 9, 2, "99"); },
       {"graph.g2o:9: edge 3 -> 99: unknown vertex 99"}},
      {"no vertices",
       [](auto d) { WriteText(d / "graph.g2o", "# empty\n"); },
       {"graph.g2o: no VERTEX_SE3:QUAT line"}},
      {"wrong image size",
       [](auto d) { WriteText(d / "keyframes/1/color.png", Png(64, 48, CV_8UC3)); },
       {"keyframes/1/color.png: image size 64x48 does not match the calibration 320x240"}},
      {"8-bit depth",
       [](auto d) { WriteText(d / "keyframes/1/depth.png", Png(320, 240, CV_8UC1)); },
       {"keyframes/1/depth.png: is 8-bit grey, must be 16-bit single channel"}},
      {"corrupt png",
       [](auto d) {
         std::string png = ReadText(d / "keyframes/0/color.png");
         for (size_t i = 100; i + 20 < png.size(); i += 5) png[i] = char(png[i] ^ 0x33);
         WriteText(d / "keyframes/0/color.png", png);
       },
       {"keyframes/0/color.png: is not a valid PNG"}},
      {"right image without baseline",
       [](auto d) { fs::copy_file(d / "keyframes/0/color.png", d / "keyframes/0/right.png"); },
       {"keyframes/0/right.png is present but the camera's stereo_baseline is 0"}},
      {"truncated cloud",
       [](auto d) {
         std::string ply = ReadText(d / "keyframes/4/cloud.ply");
         WriteText(d / "keyframes/4/cloud.ply", ply.substr(0, ply.size() - 7));
       },
       {"keyframes/4/cloud.ply: truncated"}},
      {"NaN cloud point",
       [](auto d) {
         ASSERT_TRUE(core::WritePly(d / "keyframes/4/cloud.ply", {{0, NAN, 1}}).ok());
       },
       {"keyframes/4/cloud.ply: cloud point 0 is not finite"}},
      {"extra keyframe folder",
       [](auto d) { fs::create_directories(d / "keyframes/17"); },
       {"keyframes/17: not the folder of a vertex in graph.g2o"}},
      // Symbolic links: a bundle holds its files itself, so that reading it never leaves it.
      {"link out of keyframes/",
       [](auto d) { fs::create_directory_symlink("../../../../../etc", d / "keyframes/etc"); },
       {"keyframes/etc: is a symbolic link (to ../../../../../etc)"}},
      {"keyframe folder that is a link",
       [](auto d) {
         fs::rename(d / "keyframes/2", d.parent_path() / (d.filename().string() + "_kf2"));
         fs::create_directory_symlink(d.parent_path() / (d.filename().string() + "_kf2"),
                                      d / "keyframes/2");
       },
       {"keyframes/2: is a symbolic link"}},
      {"keyframes/ a link",
       [](auto d) {
         fs::rename(d / "keyframes", d.parent_path() / (d.filename().string() + "_kfs"));
         fs::create_directory_symlink(d.parent_path() / (d.filename().string() + "_kfs"),
                                      d / "keyframes");
       },
       {"keyframes: is a symbolic link"}},
      {"cloud that is a link",
       [](auto d) {
         fs::rename(d / "keyframes/1/cloud.ply", d.parent_path() / (d.filename().string() + ".ply"));
         fs::create_symlink(d.parent_path() / (d.filename().string() + ".ply"),
                            d / "keyframes/1/cloud.ply");
       },
       {"keyframes/1/cloud.ply: is a symbolic link"}},
      {"labels.csv that is a link",
       [](auto d) {
         fs::rename(d / "labels.csv", d / "labels_elsewhere.csv");
         fs::create_symlink("labels_elsewhere.csv", d / "labels.csv");
       },
       {"labels.csv: is a symbolic link (to labels_elsewhere.csv)"}},
      {"right.png a link to nothing",
       [](auto d) { fs::create_symlink("/nonexistent/right.png", d / "keyframes/0/right.png"); },
       {"keyframes/0/right.png: is a symbolic link (to /nonexistent/right.png)"}},
      {"bad labels row",
       [](auto d) { SetLine(d / "labels.csv", 4, "2;office"); },
       {"labels.csv:4: malformed row '2;office'"}},
      {"unknown vertex in labels",
       [](auto d) { SetLine(d / "labels.csv", 6, "99,office"); },
       {"labels.csv:6: unknown vertex 99"}},
      {"duplicate labels row",
       [](auto d) { SetLine(d / "labels.csv", 6, "0,office"); },
       {"labels.csv:6: duplicate row for vertex 0 (first on line 2)"}},
      {"upper-case label",
       [](auto d) { SetLine(d / "labels.csv", 2, "0,Corridor"); },
       {"labels.csv:2: vertex 0: label 'Corridor'", "[a-z0-9_-]"}},
      {"labels with BOM",
       [](auto d) { WriteText(d / "labels.csv", "\xEF\xBB\xBF" + ReadText(d / "labels.csv")); },
       {"labels.csv: unknown label encoding", "byte-order mark"}},
      {"labels in Latin-1",
       [](auto d) { SetLine(d / "labels.csv", 3, "1,caf\xE9"); },
       {"labels.csv: unknown label encoding", "not UTF-8"}},
      {"labels header",
       [](auto d) { SetLine(d / "labels.csv", 1, "id,place"); },
       {"labels.csv:1: the first line must be the header 'vertex_id,label'"}},
      {"missing labels.csv", [](auto d) { fs::remove(d / "labels.csv"); }, {"labels.csv: missing"}},
      {"bad timestamp",
       [](auto d) { SetLine(d / "vertex_times.csv", 4, "2,soon"); },
       {"vertex_times.csv:4: vertex 2: timestamp 'soon'"}},
      {"missing yaml key",
       [](auto d) { SetLine(d / "session.yaml", 4, "# no device"); },
       {"session.yaml", "missing key 'device'"}},
      {"missing camera key",
       [](auto d) { SetLine(d / "session.yaml", 9, "  # no fx"); },
       {"session.yaml", "missing key 'camera.fx'"}},
      {"bad format version",
       [](auto d) { SetLine(d / "session.yaml", 1, "format: exomap-bundle/2"); },
       {"session.yaml:1: unknown format version 'exomap-bundle/2'"}},
      {"not a number",
       [](auto d) { SetLine(d / "session.yaml", 9, "  fx: wide"); },
       {"session.yaml:9: 'camera.fx' must be a number, found 'wide'"}},
      {"unknown key",
       [](auto d) { SetLine(d / "session.yaml", 11, "  cy_typo: 120"); },
       {"session.yaml:11: unknown key 'camera.cy_typo'"}},
      {"bad start time",
       [](auto d) { SetLine(d / "session.yaml", 5, "start_time: 2026-12-12 10:00"); },
       {"session.yaml:5: start_time '2026-12-12 10:00' is not ISO 8601 UTC"}},
      {"id not a UUID",
       [](auto d) { SetLine(d / "session.yaml", 2, "id: walk-1"); },
       {"session.yaml: session id 'walk-1'", "must be a UUID"}},
      {"negative focal length",
       [](auto d) { SetLine(d / "session.yaml", 10, "  fy: -1"); },
       {"session.yaml: camera: focal lengths"}},
      {"huge camera",
       [](auto d) { SetLine(d / "session.yaml", 7, "  width: 100000"); },
       {"session.yaml: camera: image size 100000x240 exceeds the limit"},
       StatusCode::kResourceExhausted},
      {"broken yaml",
       [](auto d) { SetLine(d / "session.yaml", 6, "camera: [unclosed"); },
       {"session.yaml:", "not valid YAML"}},
  };
}

TEST_F(BundleTest, MalformedBundlesNameFileAndLine) {
  // The written file layout the cases rely on.
  const fs::path reference = WriteSynthetic("reference");
  ASSERT_EQ(Lines(ReadText(reference / "session.yaml"))[8].substr(0, 5), "  fx:");
  ASSERT_EQ(Lines(ReadText(reference / "graph.g2o"))[6].substr(0, 15), "EDGE_SE3:QUAT 1");
  int n = 0;
  for (const Malformed& c : MalformedCases()) {
    SCOPED_TRACE(c.name);
    const fs::path dir = root_ / ("case" + std::to_string(n++));
    fs::copy(reference, dir, fs::copy_options::recursive);
    c.edit(dir);
    core::StatusOr<core::Session> read = ReadBundle(dir);
    ASSERT_FALSE(read.ok());
    EXPECT_EQ(read.status().code(), c.code) << read.status().ToString();
    for (const std::string& e : c.expected) EXPECT_THAT(read.status().message(), HasSubstr(e));
  }
  EXPECT_GE(n, 36);
}

// What OpenBundle refuses is what ReadBundle refuses before reading any keyframe: the
// uploader, which opens a bundle with OpenBundle, sends nothing for these.
TEST_F(BundleTest, OpenBundleRefusesTheLayoutReadBundleRefuses) {
  const fs::path reference = WriteSynthetic("reference");
  ASSERT_TRUE(OpenBundle(reference).ok());
  std::set<std::string> refused_on_open;
  int n = 0;
  for (const Malformed& c : MalformedCases()) {
    const fs::path dir = root_ / ("case" + std::to_string(n++));
    fs::copy(reference, dir, fs::copy_options::recursive);
    c.edit(dir);
    core::StatusOr<core::SessionHeader> opened = OpenBundle(dir);
    if (opened.ok()) continue;  // a keyframe's file: found as the keyframe is read
    SCOPED_TRACE(c.name);
    refused_on_open.insert(c.name);
    core::StatusOr<core::Session> read = ReadBundle(dir);
    ASSERT_FALSE(read.ok());
    EXPECT_EQ(opened.status().ToString(), read.status().ToString());
  }
  for (const char* layout : {"link out of keyframes/", "keyframe folder that is a link",
                             "keyframes/ a link", "extra keyframe folder",
                             "labels.csv that is a link"}) {
    EXPECT_EQ(refused_on_open.count(layout), 1u) << layout;
  }
}

}  // namespace
}  // namespace exomap::client
