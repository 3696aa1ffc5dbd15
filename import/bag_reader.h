#pragma once
// One interface over ROS 2 bags in either storage format (MCAP, rosbag2's SQLite3 .db3):
// the topic list, and the messages streamed one at a time in time order, never all held.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace exomap::import {

// One topic of a bag.
struct BagTopic {
  std::string name;                  // "/camera/color/image_raw"
  std::string type;                  // "sensor_msgs/msg/Image"
  std::string serialization_format;  // "cdr"
  int64_t message_count = 0;
};

// One message as stored: the bag's receive time and the serialised payload.
struct BagMessage {
  const BagTopic* topic = nullptr;
  int64_t log_time_ns = 0;
  int64_t index = 0;  // 0-based position among the messages of its topic
  std::string data;
};

// Called once per message; a non-OK status stops the read and is returned.
using MessageVisitor = std::function<core::Status(const BagMessage&)>;

class BagReader {
 public:
  virtual ~BagReader() = default;
  // The bag's topics, sorted by name.
  virtual const std::vector<BagTopic>& topics() const = 0;
  // Streams the messages of `topic_names` (all topics when empty) from the start: .db3 in
  // log-time order, MCAP in file order (rosbag2 writes in receive order), each topic's log
  // times non-decreasing or "timestamps out of order". Errors name the file, and the topic
  // and message index when a message is at fault ("talker.mcap: topic /chatter message 3").
  virtual core::Status Read(const std::set<std::string>& topic_names,
                            const MessageVisitor& visit) = 0;
  // The file(s) read, for messages.
  virtual std::string description() const = 0;

  // Returns the topic called `name`, or nullptr.
  const BagTopic* FindTopic(const std::string& name) const;
};

// Opens a bag: a .mcap or .db3 file, or a rosbag2 folder (its metadata.yaml's
// relative_file_paths, else the .mcap / .db3 files in it, read one after the other).
core::StatusOr<std::unique_ptr<BagReader>> OpenBag(const std::filesystem::path& path);

// Opens one MCAP file (import/mcap_reader.cc).
core::StatusOr<std::unique_ptr<BagReader>> OpenMcap(const std::filesystem::path& file);
// Opens one rosbag2 SQLite3 file (import/db3_reader.cc).
core::StatusOr<std::unique_ptr<BagReader>> OpenDb3(const std::filesystem::path& file);

}  // namespace exomap::import
