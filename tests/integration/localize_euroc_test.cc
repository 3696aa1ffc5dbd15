// Localization on real images: the first 32 EuRoC V1_01 stereo frames (imported with the
// corrected ground truth as odometry, depth from stereo) make the map; the next 16 frames,
// imported the same way and never uploaded, are localized against it. The map session is
// the map frame and keeps its uploaded poses, so a query's truth is its own vertex pose.
// Skips when the real-data folder (EXOMAP_DATA_DIR, see docs/benchmarks.md) lacks them.

#include <gtest/gtest.h>

#include "client/bundle/bundle.h"
#include "client/exomap_client.h"
#include "client/localization_client.h"
#include "tests/integration/daemon_process.h"
#include "tests/integration/map_truth.h"
#include "tests/missing_data.h"

namespace exomap::testing {
namespace {

namespace fs = std::filesystem;
const fs::path kData = exomap::testing::RealData();

CommandResult Import(const fs::path& out, const std::string& frames) {
  return RunBinary("exomap", {"bundle", "import", "euroc",
                              (kData / "euroc_images" / "V1_01_start").string(), "--trajectory",
                              (kData / "euroc_groundtruth" / "V1_01_easy.txt").string(), "--out",
                              out.string(), "--frames", frames, "--keyframe-distance", "0.05",
                              "--keyframe-rotation", "3", "--keyframe-interval", "0"});
}

TEST(LocalizeEurocTest, LaterRealFramesAreFoundWithinFiveCentimetres) {
  const std::string missing = exomap::testing::MissingData({kData / "euroc_images" / "V1_01_start"});
  if (!missing.empty()) GTEST_SKIP() << missing;
  TempDir dir;
  CommandResult map_import = Import(dir.path() / "map", "1:32");
  ASSERT_EQ(map_import.exit_code, 0) << map_import.err;
  CommandResult query_import = Import(dir.path() / "queries", "33:48");
  ASSERT_EQ(query_import.exit_code, 0) << query_import.err;

  DaemonProcess daemon;
  ASSERT_TRUE(daemon.Start(dir.path() / "exomap.db")) << daemon.error();
  CommandResult up = RunBinary("exomap", {"--server", daemon.address(), "upload",
                                          (dir.path() / "map").string(), "--wait"});
  ASSERT_EQ(up.exit_code, 0) << up.out << up.err;

  auto queries = client::ReadBundleHeader(dir.path() / "queries");
  ASSERT_TRUE(queries.ok()) << queries.status().ToString();
  client::ExomapClient exomap(daemon.address());
  client::LocalizationClient localizer(exomap.channel());
  int within = 0;
  double worst = 0;
  for (const core::Vertex& v : queries->vertices) {
    auto k = client::QueryFromBundle(dir.path() / "queries", *queries, v.id);
    ASSERT_TRUE(k.ok()) << k.status().ToString();
    k->T_odom_base.reset();
    auto answer = localizer.Localize({*k}, queries->camera);
    ASSERT_TRUE(answer.ok()) << answer.status().ToString();
    if (!answer->localized()) continue;
    const PoseError e = ErrorOf(answer->result.T_map_base, v.T_m_b.ToIsometry());
    within += e.Within(0.05, 2.0);
    worst = std::max(worst, e.translation);
  }
  EXPECT_EQ(within, static_cast<int>(queries->vertices.size()))
      << "worst localized error " << worst << " m";
}

}  // namespace
}  // namespace exomap::testing
