// The optimiser on the standard 3D pose-graph benchmarks in pose_graphs/ of the real-data
// folder (EXOMAP_DATA_DIR, see docs/benchmarks.md).
//
// Reference costs. Our cost is Ceres' ½Σ‖r‖² with the files' information applied to
// (translation, rotation vector), the convention of Ceres' pose_graph_3d example (see
// core/pose_graph/se3_residual.h). SE-Sync (Rosen et al., IJRR 2019, Table 3) reports the
// certified global optima f* of its objective Σ κ‖R_j − R_i R̂‖²_F + τ‖t_j − t_i − R_i t̂‖²,
// with κ, τ taken from the same files; to first order f* = Σ‖r‖², i.e. twice our cost:
//   parking-garage f* = 1.263   -> ours ≈ 0.632
//   torus3D        f* = 2.4227e4 -> ours ≈ 1.2114e4
// sphere_bignoise_vertex3 is not in that table. OpenCV's pose-graph test
// (modules/rgbd test_pose_graph.cpp, a port of the Ceres formulation with the 2·vec(q)
// rotation error) requires ½Σ‖r‖² ≤ 1.47723e6 on it; our rotation-vector error is larger
// than 2·sin(θ/2) for this file's large residuals, and we measured 1.494e6. From the files'
// own (odometric) initial poses plain LM stalls in a local minimum on sphere (3.49e6 after
// 164 iterations, ~2 min) and is slow on torus, so the tests start from the chordal
// initialisation (Carlone et al., ICRA 2015) as SE-Sync's comparisons do.
#include <gtest/gtest.h>

#include "tests/core/pose_graph/g2o_files.h"

namespace exomap::core {
namespace {

using testing::BuildFromFile;
using testing::LoadG2oFile;
using testing::PlainOptions;
using testing::PoseGraphFile;

struct Benchmark {
  const char* file;
  double min_cost;
  double max_cost;
};

class G2oBenchmarkTest : public ::testing::TestWithParam<Benchmark> {};

TEST_P(G2oBenchmarkTest, ReachesKnownCost) {
  const Benchmark& b = GetParam();
  const std::filesystem::path path = PoseGraphFile(b.file);
  if (const auto missing = exomap::testing::MissingData({path}); !missing.empty()) GTEST_SKIP() << missing;
  StatusOr<G2oGraph> file = LoadG2oFile(path);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  PoseGraph graph;
  ASSERT_TRUE(BuildFromFile(*file, &graph).ok());
  ASSERT_TRUE(graph.InitializeChordal().ok());
  StatusOr<PoseGraphResult> result = graph.Optimize(PlainOptions());
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->termination, PoseGraphTermination::kConvergence) << result->message;
  EXPECT_GE(result->final_cost, b.min_cost);
  EXPECT_LE(result->final_cost, b.max_cost) << "initial " << result->initial_cost;
}

INSTANTIATE_TEST_SUITE_P(Files, G2oBenchmarkTest,
                         ::testing::Values(Benchmark{"parking-garage.g2o", 0.62, 0.645},
                                           Benchmark{"torus3D.g2o", 1.20e4, 1.225e4},
                                           Benchmark{"sphere_bignoise_vertex3.g2o", 1.40e6,
                                                     1.52e6}));

TEST(G2oBenchmarkTest, GarageFromOdometryReachesTheSameOptimum) {
  const std::filesystem::path path = PoseGraphFile("parking-garage.g2o");
  if (const auto missing = exomap::testing::MissingData({path}); !missing.empty()) GTEST_SKIP() << missing;
  StatusOr<G2oGraph> file = LoadG2oFile(path);
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  PoseGraph graph;
  ASSERT_TRUE(BuildFromFile(*file, &graph).ok());
  StatusOr<PoseGraphResult> result = graph.Optimize(PlainOptions());
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_LT(result->final_cost, 0.645);
  EXPECT_GT(result->initial_cost, 1000 * result->final_cost);
}

}  // namespace
}  // namespace exomap::core
