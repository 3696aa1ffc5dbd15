#include "tests/integration/seeded_store.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "client/bundle/synthetic_bundle.h"
#include "core/change/change_detection.h"
#include "core/merge/keyframe_features.h"
#include "core/store/map_store.h"
#include "storage/sqlite_store.h"

namespace exomap::testing {
namespace {

// Inserts every keyframe cloud of `session`, placed at its uploaded vertex poses.
void InsertSession(const core::Session& session, octomap::OcTree* tree) {
  for (size_t i = 0; i < session.keyframes.size(); ++i) {
    const core::Pose& T = session.header.vertices[i].T_m_b;
    for (const Eigen::Vector3f& p : session.keyframes[i].cloud) {
      const Eigen::Vector3d w = T.rotation * p.cast<double>() + T.translation;
      tree->updateNode(octomap::point3d(w.x(), w.y(), w.z()), true);
    }
  }
}

}  // namespace

std::vector<std::string> SeedStore(const std::filesystem::path& path, const std::vector<int>& seeds,
                                   bool with_octrees) {
  std::filesystem::create_directories(path.parent_path());
  auto store = storage::SqliteStore::Open(path);
  EXPECT_TRUE(store.ok()) << store.status().ToString();
  if (!store.ok()) return {};
  std::vector<core::Session> sessions;
  std::vector<std::string> ids;
  for (int seed : seeds) {
    client::SyntheticSessionOptions options;
    options.seed = static_cast<uint32_t>(seed);
    options.keyframes = 4;
    sessions.push_back(client::MakeSyntheticSession(options));
    ids.push_back(sessions.back().header.id);
    auto put = (*store)->PutSession(sessions.back(), "seeded-" + std::to_string(seed));
    EXPECT_TRUE(put.ok()) << put.status().ToString();
    auto features = core::merge::ComputeKeyframeFeatures(**store, ids.back(), nullptr);
    EXPECT_TRUE(features.ok()) << features.status().ToString();
  }
  auto vocabulary = core::merge::TrainVocabularyFromSessions(**store, {ids[0]}, {});
  EXPECT_TRUE(vocabulary.ok()) << vocabulary.status().ToString();
  if (!vocabulary.ok()) return {};
  EXPECT_TRUE((*store)->PutMapBlob("vocabulary", vocabulary->Serialize()).ok());
  for (const std::string& id : ids) {
    EXPECT_TRUE(core::merge::ComputeKeyframeFeatures(**store, id, &*vocabulary).ok());
  }
  core::MapState state;
  octomap::OcTree lifelong(0.05);
  for (size_t v = 0; v < sessions.size(); ++v) {
    state.version = static_cast<int64_t>(v + 1);
    state.sessions.push_back(ids[v]);
    for (const core::Vertex& vertex : sessions[v].header.vertices) {
      state.poses[{ids[v], vertex.id}] = vertex.T_m_b;
    }
    std::map<std::string, std::string> blobs;
    if (with_octrees) {
      octomap::OcTree added(0.05), removed(0.05);
      InsertSession(sessions[v], &added);
      InsertSession(sessions[v], &lifelong);
      blobs[core::kLifelongOctreeBlob] = core::change::SerializeOctree(lifelong);
      blobs[core::kAddedOctreeBlob] = core::change::SerializeOctree(added);
      blobs[core::kRemovedOctreeBlob] = core::change::SerializeOctree(removed);
    }
    auto committed =
        (*store)->CommitVersion(state, ids[v], core::SessionState::kMerged, "", blobs);
    EXPECT_TRUE(committed.ok()) << committed.ToString();
  }
  return ids;
}

}  // namespace exomap::testing
