#pragma once
// Loading the standard benchmark graphs of pose_graphs/ in the real-data folder
// (EXOMAP_DATA_DIR, see docs/benchmarks.md) into a PoseGraph.

#include <filesystem>
#include <fstream>
#include <string>

#include "core/io/g2o.h"
#include "core/pose_graph/pose_graph.h"
#include "tests/missing_data.h"

namespace exomap::core::testing {

inline std::filesystem::path PoseGraphFile(const std::string& name) {
  return exomap::testing::RealData() / "pose_graphs" / name;
}

inline StatusOr<G2oGraph> LoadG2oFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  return ParseG2o(in, path.filename().string());
}

// Builds a file's graph as session 0 with its first vertex fixed.
inline Status BuildFromFile(const G2oGraph& file, PoseGraph* graph) {
  EXOMAP_RETURN_IF_ERROR(graph->AddSession(0, file.vertices));
  EXOMAP_RETURN_IF_ERROR(graph->AddSessionEdges(0, file.edges));
  return graph->SetConstant({0, file.vertices.front().id});
}

// Plain least squares (no robust loss), up to 200 iterations, both cores.
inline PoseGraphOptions PlainOptions() {
  PoseGraphOptions options;
  options.robust_loop = false;
  options.max_iterations = 200;
  options.num_threads = 2;
  return options;
}

}  // namespace exomap::core::testing
