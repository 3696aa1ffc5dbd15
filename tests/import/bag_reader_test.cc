// Both bag readers on rosbag2's own test bags (from the real-data folder beside the
// checkout): topics, types and message counts as their metadata.yaml records them.

#include "import/bag_reader.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>

#include "import/cdr_reader.h"
#include "tests/missing_data.h"

namespace exomap::import {
namespace {

namespace fs = std::filesystem;

const fs::path kBags = exomap::testing::RealData() / "rosbag2";

struct Expected {
  std::string type, format;
  int64_t count = 0;
};

std::map<std::string, Expected> ReadMetadata(const fs::path& bag) {
  std::map<std::string, Expected> topics;
  YAML::Node root = YAML::LoadFile((bag / "metadata.yaml").string());
  for (const auto& t : root["rosbag2_bagfile_information"]["topics_with_message_count"]) {
    const auto& m = t["topic_metadata"];
    topics[m["name"].as<std::string>()] = {m["type"].as<std::string>(),
                                           m["serialization_format"].as<std::string>(),
                                           t["message_count"].as<int64_t>()};
  }
  return topics;
}

class RosbagTestBags : public ::testing::TestWithParam<std::string> {};

TEST_P(RosbagTestBags, TopicsTypesAndCountsMatchMetadata) {
  const fs::path bag = kBags / GetParam();
  if (!fs::exists(bag / "metadata.yaml")) {
    GTEST_SKIP() << "rosbag2's test bag is not in the real-data folder: "
                 << (bag / "metadata.yaml").lexically_normal().string();
  }
  const auto expected = ReadMetadata(bag);
  ASSERT_FALSE(expected.empty());
  auto reader = OpenBag(bag);
  ASSERT_TRUE(reader.ok()) << reader.status().ToString();
  std::map<std::string, Expected> actual;
  for (const BagTopic& t : (*reader)->topics()) {
    actual[t.name] = {t.type, t.serialization_format, t.message_count};
  }
  // A topic recorded with no message may have no channel in an MCAP file; every topic that
  // has messages must be there with its type.
  for (const auto& [name, e] : expected) {
    SCOPED_TRACE(name);
    if (e.count == 0 && !actual.count(name)) continue;
    ASSERT_TRUE(actual.count(name));
    EXPECT_EQ(actual[name].type, e.type);
    EXPECT_EQ(actual[name].format, e.format);
    EXPECT_EQ(actual[name].count, e.count);
  }
  for (const auto& [name, a] : actual) EXPECT_TRUE(expected.count(name)) << name;

  // Streaming all messages gives the same counts, per-topic indexes 0..n-1 in time order.
  std::map<std::string, int64_t> streamed;
  int64_t last_time = 0;
  core::Status read = (*reader)->Read({}, [&](const BagMessage& m) {
    EXPECT_EQ(m.index, streamed[m.topic->name]++);
    EXPECT_GE(m.log_time_ns, last_time);
    last_time = m.log_time_ns;
    CdrReader cdr(reinterpret_cast<const uint8_t*>(m.data.data()), m.data.size());
    EXPECT_TRUE(cdr.ok()) << m.topic->name << " " << m.index << ": " << cdr.status().ToString();
    return core::Status::Ok();
  });
  ASSERT_TRUE(read.ok()) << read.ToString();
  for (const auto& [name, e] : expected) EXPECT_EQ(streamed[name], e.count) << name;
}

INSTANTIATE_TEST_SUITE_P(Bags, RosbagTestBags,
                         ::testing::Values("mcap/cdr_test", "mcap/talker", "mcap/test_bag_for_seek",
                                           "sqlite3/cdr_test", "sqlite3/talker",
                                           "sqlite3/test_bag_for_seek"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name) c = std::isalnum(c) ? c : '_';
                           return name;
                         });

// The talker bags hold std_msgs/String: the CDR strings decode, the same in both formats.
TEST(RosbagTalker, StringsDecodeTheSameInBothFormats) {
  std::map<std::string, std::vector<std::string>> text;
  for (const char* format : {"mcap", "sqlite3"}) {
    const fs::path bag = kBags / format / "talker";
    if (!fs::exists(bag)) {
      GTEST_SKIP() << "rosbag2's test bag is not in the real-data folder: "
                   << bag.lexically_normal().string();
    }
    auto reader = OpenBag(bag);
    ASSERT_TRUE(reader.ok()) << reader.status().ToString();
    core::Status read = (*reader)->Read({"/topic"}, [&](const BagMessage& m) {
      CdrReader cdr(reinterpret_cast<const uint8_t*>(m.data.data()), m.data.size());
      text[format].push_back(cdr.String("data"));
      return cdr.status();
    });
    ASSERT_TRUE(read.ok()) << read.ToString();
  }
  ASSERT_EQ(text["mcap"].size(), 10u);
  EXPECT_EQ(text["mcap"], text["sqlite3"]);
  EXPECT_EQ(text["mcap"][0], "Hello, world! 0");
  EXPECT_EQ(text["mcap"][9], "Hello, world! 9");
}

TEST(OpenBag, RefusesWhatIsNotABag) {
  auto missing = OpenBag("/nonexistent/bag");
  EXPECT_EQ(missing.status().code(), core::StatusCode::kNotFound);
  auto wrong = OpenBag(fs::path(EXOMAP_SOURCE_DIR) / "CMakeLists.txt");
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.status().message().find("unknown bag storage"), std::string::npos);
}

}  // namespace
}  // namespace exomap::import
