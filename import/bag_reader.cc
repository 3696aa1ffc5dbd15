// Opening a bag by path, and a bag split over several files read one after the other.

#include "import/bag_reader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>

namespace exomap::import {
namespace {

namespace fs = std::filesystem;
using core::Status;

// A rosbag2 folder whose files (split by size or duration) follow each other in time.
class SplitBag : public BagReader {
 public:
  SplitBag(std::vector<std::unique_ptr<BagReader>> parts, std::string description)
      : parts_(std::move(parts)), description_(std::move(description)) {
    std::map<std::string, BagTopic> by_name;
    for (const auto& part : parts_) {
      for (const BagTopic& t : part->topics()) {
        BagTopic& merged = by_name[t.name];
        const int64_t count = merged.message_count;
        merged = t;
        merged.message_count = count + t.message_count;
      }
    }
    for (auto& [name, t] : by_name) topics_.push_back(std::move(t));
  }

  const std::vector<BagTopic>& topics() const override { return topics_; }
  std::string description() const override { return description_; }

  Status Read(const std::set<std::string>& topic_names, const MessageVisitor& visit) override {
    std::map<std::string, int64_t> offset;  // messages of each topic in earlier parts
    std::map<std::string, int64_t> last_time;
    for (const auto& part : parts_) {
      std::set<std::string> present;
      for (const std::string& name : topic_names) {
        if (part->FindTopic(name)) present.insert(name);
      }
      if (!topic_names.empty() && present.empty()) continue;
      EXOMAP_RETURN_IF_ERROR(part->Read(present, [&](const BagMessage& m) -> Status {
        BagMessage shifted = m;
        shifted.topic = FindTopic(m.topic->name);
        shifted.index = m.index + offset[m.topic->name];
        auto last = last_time.find(m.topic->name);
        if (last != last_time.end() && m.log_time_ns < last->second) {
          return core::InvalidArgument(part->description() + ": topic " + m.topic->name +
                                       " message " + std::to_string(shifted.index) +
                                       ": timestamps out of order across the bag's files");
        }
        last_time[m.topic->name] = m.log_time_ns;
        return visit(shifted);
      }));
      for (const BagTopic& t : part->topics()) offset[t.name] += t.message_count;
    }
    return Status::Ok();
  }

 private:
  std::vector<std::unique_ptr<BagReader>> parts_;
  std::vector<BagTopic> topics_;
  std::string description_;
};

core::StatusOr<std::unique_ptr<BagReader>> OpenFile(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".mcap") return OpenMcap(file);
  if (ext == ".db3") return OpenDb3(file);
  return core::InvalidArgument(file.string() +
                               ": unknown bag storage (expected a .mcap or .db3 file)");
}

// The bag's files as metadata.yaml lists them, else every .mcap / .db3 in the folder.
core::StatusOr<std::vector<fs::path>> BagFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  const fs::path metadata = dir / "metadata.yaml";
  if (fs::exists(metadata)) {
    try {
      YAML::Node root = YAML::LoadFile(metadata.string());
      for (const auto& f : root["rosbag2_bagfile_information"]["relative_file_paths"]) {
        files.push_back(dir / f.as<std::string>());
      }
    } catch (const YAML::Exception& e) {
      return core::InvalidArgument(metadata.string() + ": " + e.what());
    }
  }
  if (files.empty()) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string ext = entry.path().extension().string();
      if (ext == ".mcap" || ext == ".db3") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
  }
  if (files.empty()) {
    return core::NotFound(dir.string() +
                          ": no .mcap or .db3 file and no metadata.yaml listing one");
  }
  return files;
}

}  // namespace

const BagTopic* BagReader::FindTopic(const std::string& name) const {
  for (const BagTopic& t : topics()) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

core::StatusOr<std::unique_ptr<BagReader>> OpenBag(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return core::NotFound(path.string() + ": no such bag");
  if (!fs::is_directory(path, ec)) return OpenFile(path);
  auto files = BagFiles(path);
  if (!files.ok()) return files.status();
  if (files->size() == 1) return OpenFile(files->front());
  std::vector<std::unique_ptr<BagReader>> parts;
  for (const fs::path& f : *files) {
    auto part = OpenFile(f);
    if (!part.ok()) return part.status();
    parts.push_back(std::move(*part));
  }
  return std::unique_ptr<BagReader>(new SplitBag(std::move(parts), path.string()));
}

}  // namespace exomap::import
