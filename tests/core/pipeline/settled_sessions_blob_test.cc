// The stored settled-sessions blob of a map version (core/pipeline/layer_blobs.cc) behind the
// common blob header: version 2 round-trips through LayerBlobs and LoadLayers, the
// header-less version-1 bytes of earlier releases still load the same, damage is DataLoss.

#include <gtest/gtest.h>

#include "core/common/blob_header.h"
#include "core/pipeline/map_layers.h"
#include "storage/sqlite_store.h"
#include "tests/temp_dir.h"

namespace exomap::core::pipeline {
namespace {

// Version blobs of version 1 only; everything else is unused by LoadLayers.
class BlobsOnlyMapStore : public MapStore {
 public:
  explicit BlobsOnlyMapStore(std::map<std::string, std::string> blobs) : blobs_(std::move(blobs)) {}
  StatusOr<std::string> GetVersionBlob(int64_t version, const std::string& name) override {
    auto it = blobs_.find(name);
    if (version != 1 || it == blobs_.end()) return NotFound(name);
    return it->second;
  }
  StatusOr<MapState> LoadHead() override { return Unused(); }
  StatusOr<MapState> LoadVersion(int64_t) override { return Unused(); }
  Status CommitVersion(const MapState&, const std::string&, SessionState, const std::string&,
                       const std::map<std::string, std::string>&) override {
    return Unused();
  }
  StatusOr<int64_t> NextVersionNumber() override { return Unused(); }
  StatusOr<RollbackResult> Rollback(int64_t) override { return Unused(); }
  StatusOr<std::vector<MapVersionInfo>> ListVersions() override { return Unused(); }
  Status ReplaceVocabulary(const std::string&, const std::string&,
                           const std::vector<KeyframeBowBlob>&) override {
    return Unused();
  }
  StatusOr<std::string> GetMapBlob(const std::string&) override { return Unused(); }
  Status PutMapBlob(const std::string&, const std::string&) override { return Unused(); }

 private:
  static Status Unused() { return FailedPrecondition("not used by LoadLayers"); }
  std::map<std::string, std::string> blobs_;
};

MapLayers SampleLayers() {
  auto tree = std::make_shared<octomap::OcTree>(0.1);
  tree->updateNode(octomap::point3d(0.55f, 0.25f, 0.15f), true);
  MapLayers layers;
  layers.version = 1;
  layers.lifelong = tree;
  layers.settled = tree;
  layers.settled_sessions = {{"session-a", "session-b"}, 0x0123456789abcdefULL};
  return layers;
}

// The version-1 bytes earlier releases stored: the pose digest, the id count, each id's
// length and bytes, then a CRC-32 of all of that.
std::string VersionOneBytes(const SettledSessions& settled) {
  std::string out;
  auto put = [&out](const auto& v) { out.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  put(settled.pose_digest);
  put(static_cast<uint64_t>(settled.ids.size()));
  for (const std::string& id : settled.ids) {
    put(static_cast<uint32_t>(id.size()));
    out += id;
  }
  put(Crc32(out));
  return out;
}

class SettledSessionsBlob : public ::testing::Test {
 protected:
  void SetUp() override {
    auto store = storage::SqliteStore::Open(dir_.path() / "exomap.db");
    ASSERT_TRUE(store.ok()) << store.status().message();
    store_ = std::move(store).value();
  }

  // The layers LoadLayers reads back from `blobs` as version 1.
  StatusOr<MapLayers> Load(std::map<std::string, std::string> blobs) {
    BlobsOnlyMapStore maps(std::move(blobs));
    MapState state;
    state.version = 1;
    return LoadLayers(maps, *store_, state, MapLayerOptions());
  }

  testing::TempDir dir_;
  std::unique_ptr<storage::SqliteStore> store_;
};

TEST_F(SettledSessionsBlob, RoundTripsWithTheCommonHeader) {
  const std::map<std::string, std::string> blobs = LayerBlobs(SampleLayers());
  ASSERT_TRUE(blobs.count(kSettledSessionsBlob));
  EXPECT_EQ(BlobVersion({"settled sessions", "EXSS", 2}, blobs.at(kSettledSessionsBlob)), 2u);
  StatusOr<MapLayers> back = Load(blobs);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->settled_sessions, SampleLayers().settled_sessions);
}

TEST_F(SettledSessionsBlob, BlobStoredByAnEarlierReleaseLoadsTheSame) {
  std::map<std::string, std::string> blobs = LayerBlobs(SampleLayers());
  blobs[kSettledSessionsBlob] = VersionOneBytes(SampleLayers().settled_sessions);
  StatusOr<MapLayers> back = Load(blobs);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->settled_sessions, SampleLayers().settled_sessions);
  EXPECT_EQ(LayerBlobs(*back).at(kSettledSessionsBlob),
            LayerBlobs(SampleLayers()).at(kSettledSessionsBlob));
}

TEST_F(SettledSessionsBlob, AFlippedByteIsDataLoss) {
  std::map<std::string, std::string> blobs = LayerBlobs(SampleLayers());
  std::string& bytes = blobs[kSettledSessionsBlob];
  bytes[bytes.size() - 2] ^= 0x01;  // inside the last id
  const Status status = Load(blobs).status();
  EXPECT_EQ(status.code(), StatusCode::kDataLoss);
  EXPECT_NE(status.message().find("settled sessions blob: CRC mismatch"), std::string::npos)
      << status.message();
}

}  // namespace
}  // namespace exomap::core::pipeline
