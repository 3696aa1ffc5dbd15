// Robustness on a real benchmark: torus3D.g2o with 10 % of its loop edges replaced by wrong
// ones (random relative poses within ±5 m, any rotation). torus3D is used because its
// information matches its residuals (optimal ½χ² ≈ ½·(6·edges − 6·vertices)); the
// parking-garage file states σ = 1 m for centimetre residuals, so no loss scale in sigma
// units separates its wrong loops (measured: 10–115 m RMSE robust or not, from either start).
#include <gtest/gtest.h>

#include "tests/core/pose_graph/g2o_files.h"
#include "tests/core/pose_graph/synthetic_graph.h"

namespace exomap::core {
namespace {

// Chordal initialisation then LM; returns the optimised vertices.
std::vector<Vertex> Solve(const G2oGraph& file, const std::vector<Edge>& edges, bool robust) {
  G2oGraph copy = file;
  copy.edges = edges;
  PoseGraph graph;
  EXPECT_TRUE(testing::BuildFromFile(copy, &graph).ok());
  EXPECT_TRUE(graph.InitializeChordal().ok());
  PoseGraphOptions options = testing::PlainOptions();
  options.robust_loop = robust;
  StatusOr<PoseGraphResult> result = graph.Optimize(options);
  EXPECT_TRUE(result.ok()) << result.status().ToString();
  return graph.SessionVertices(0);
}

TEST(G2oOutliersTest, TorusWithTenPercentWrongLoopsRecoversWithCauchy) {
  const std::filesystem::path path = testing::PoseGraphFile("torus3D.g2o");
  if (const auto missing = exomap::testing::MissingData({path}); !missing.empty()) GTEST_SKIP() << missing;
  StatusOr<G2oGraph> file = testing::LoadG2oFile(path);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  const std::vector<Vertex> clean = Solve(*file, file->edges, false);
  std::vector<Edge> corrupted = file->edges;
  ASSERT_GT(testing::CorruptLoopEdges(&corrupted, 0.10, 11), 300);
  // Distances from the outlier-free optimum (the torus spans about 16 m).
  const double robust = testing::TranslationRmse(Solve(*file, corrupted, true), clean);
  const double plain = testing::TranslationRmse(Solve(*file, corrupted, false), clean);
  EXPECT_LT(robust, 0.15) << "metres RMSE; without the robust loss: " << plain;
  EXPECT_GT(plain, 10 * robust) << "the wrong loops should visibly hurt plain least squares";
}

}  // namespace
}  // namespace exomap::core
