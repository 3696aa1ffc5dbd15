// Place clusters: same-label vertices that are adjacent form one cluster, far-apart rooms
// with the same label form two, and crops follow the clusters' bounds.

#include "core/terrain/place_clusters.h"

#include <gtest/gtest.h>

namespace exomap::core::terrain {
namespace {

void AddVertex(core::MapState& state, std::map<core::MapVertexKey, std::string>& labels,
               const std::string& session, int64_t id, Eigen::Vector3d position, const std::string& label) {
  core::Pose pose;
  pose.translation = position;
  state.poses[{session, id}] = pose;
  if (!label.empty()) labels[{session, id}] = label;
}

TEST(PlaceClustersTest, SameLabelFarApartMakesTwoClusters) {
  core::MapState state;
  std::map<core::MapVertexKey, std::string> labels;
  for (int i = 0; i < 5; ++i) AddVertex(state, labels, "a", i, {i * 0.5, 0, 1}, "kitchen");
  for (int i = 0; i < 5; ++i) AddVertex(state, labels, "b", i, {30 + i * 0.5, 0, 1}, "kitchen");
  TerrainOptions options;
  const auto clusters = ClusterVerticesByLabel(state, labels, options);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].label, "kitchen");
  EXPECT_EQ(clusters[0].vertices.size(), 5u);
  EXPECT_EQ(clusters[1].vertices.size(), 5u);
  EXPECT_NEAR(clusters[0].centroid.x(), 1.0, 1e-12);
  EXPECT_NEAR(clusters[0].bounds.min().x(), -options.crop_margin, 1e-12);
  EXPECT_NEAR(clusters[0].bounds.max().x(), 2.0 + options.crop_margin, 1e-12);
}

TEST(PlaceClustersTest, ChainAcrossSessionsIsOneClusterAndLabelsSeparate) {
  core::MapState state;
  std::map<core::MapVertexKey, std::string> labels;
  // Two sessions walking the same corridor, interleaved 1 m apart: one chain.
  for (int i = 0; i < 10; ++i) AddVertex(state, labels, i % 2 ? "a" : "b", i, {i * 1.0, 0, 1}, "corridor");
  // A room beside the corridor (0.5 m away) with another label stays separate.
  AddVertex(state, labels, "a", 100, {3.0, 0.5, 1}, "office");
  // An unlabelled vertex forms its own cluster with label "".
  AddVertex(state, labels, "a", 200, {50, 0, 1}, "");
  const auto clusters = ClusterVerticesByLabel(state, labels, TerrainOptions());
  ASSERT_EQ(clusters.size(), 3u);
  EXPECT_EQ(clusters[0].label, "");
  EXPECT_EQ(clusters[1].label, "corridor");
  EXPECT_EQ(clusters[1].vertices.size(), 10u);
  EXPECT_EQ(clusters[2].label, "office");
}

TEST(PlaceClustersTest, SubmapBoundsDefineTheCropVolume) {
  core::MapState state;
  std::map<core::MapVertexKey, std::string> labels;
  AddVertex(state, labels, "a", 0, {0, 0, 1}, "lab");
  AddVertex(state, labels, "a", 1, {1, 0, 1}, "lab");
  std::map<core::MapVertexKey, Eigen::AlignedBox3d> submaps;
  submaps[{"a", 0}] = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -2, -0.5), Eigen::Vector3d(2, 2, 2));
  const auto clusters = ClusterVerticesByLabel(state, labels, TerrainOptions(), submaps);
  ASSERT_EQ(clusters.size(), 1u);
  // Vertex 1 has no submap box, so it adds a crop_margin (3 m) cube around itself.
  EXPECT_NEAR(clusters[0].bounds.min().x(), -2.0, 1e-12);
  EXPECT_NEAR(clusters[0].bounds.max().z(), 4.0, 1e-12);
  EXPECT_NEAR(clusters[0].bounds.max().x(), 4.0, 1e-12);
  std::vector<Eigen::Vector3f> points = {{0, 0, 0}, {3.5, 0, 0}, {4.5, 0, 0}, {0, 0, -2.5}};
  EXPECT_EQ(CropToCluster(points, clusters[0]).size(), 2u);
}

}  // namespace
}  // namespace exomap::core::terrain
