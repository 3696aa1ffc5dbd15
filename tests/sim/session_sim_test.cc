#include "sim/session_sim.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <unordered_map>

#include "client/bundle/bundle.h"
#include "core/io/ply.h"
#include "sim/mesh.h"
#include "sim/scenario.h"
#include "tests/sim/sim_test_world.h"
#include "tests/temp_dir.h"

namespace exomap::sim {
namespace {

namespace fs = std::filesystem;

// A loop around the lab that comes back along its first leg after more than 10 s.
WalkSpec LoopWalk() {
  WalkSpec w;
  w.waypoints = {{1.0, 1.0}, {3.6, 1.8}, {5.3, 2.0}, {5.0, 4.2},
                 {1.5, 4.2}, {1.0, 2.0}, {1.0, 1.0}, {3.6, 1.8}};
  return w;
}

using exomap::testing::ScratchDir;  // tests/temp_dir.h: removed when the test exits

// FNV-1a over every file's relative path and bytes, in sorted path order.
uint64_t HashTree(const fs::path& root) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), root));
  }
  std::sort(files.begin(), files.end());
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](const std::string& s) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  };
  for (const auto& f : files) {
    std::ifstream in(root / f, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    mix(f.string());
    mix(ss.str());
  }
  return h;
}

WalkRunOptions SmallRun(uint64_t seed, int width = 160, int height = 120) {
  WalkRunOptions o;
  o.session.camera = DefaultThighCamera(width, height);
  o.session.seed = seed;
  o.ground_truth.spacing = 0.02;  // tests need no 1 cm cloud
  return o;
}

TEST(SessionSim, SameSeedGivesByteIdenticalBundles) {
  const World w = testing::TestWorld();
  WalkSpec walk;
  walk.waypoints = {{1.0, 1.0}, {3.5, 1.8}, {5.2, 2.0}};
  const fs::path a = ScratchDir("det_a"), b = ScratchDir("det_b"), c = ScratchDir("det_c");
  ASSERT_TRUE(RunWalk(w, w, walk, SmallRun(42), a).ok());
  ASSERT_TRUE(RunWalk(w, w, walk, SmallRun(42), b).ok());
  ASSERT_TRUE(RunWalk(w, w, walk, SmallRun(43), c).ok());
  EXPECT_TRUE(fs::exists(a / "ground_truth" / "world.ply"));
  EXPECT_EQ(HashTree(a), HashTree(b));
  EXPECT_NE(HashTree(a), HashTree(c));
  if (!HasFailure())
    for (const auto& d : {a, b, c}) fs::remove_all(d);
}

// Ground-truth points hashed in 2 cm cells for nearest-neighbour queries.
class PointIndex {
 public:
  explicit PointIndex(const std::vector<Eigen::Vector3f>& pts) : pts_(pts) {
    for (size_t i = 0; i < pts.size(); ++i) cells_[Key(pts[i])].push_back(i);
  }
  double Nearest(const Eigen::Vector3f& p) const {
    double best = 1e9;
    const Eigen::Vector3i k = Cell(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(Key(Eigen::Vector3i(k + Eigen::Vector3i(dx, dy, dz))));
          if (it == cells_.end()) continue;
          for (size_t i : it->second) best = std::min(best, double((pts_[i] - p).norm()));
        }
    return best;
  }

 private:
  static Eigen::Vector3i Cell(const Eigen::Vector3f& p) {
    return (p / 0.02f).array().floor().cast<int>();
  }
  static int64_t Key(const Eigen::Vector3i& c) {
    return (int64_t(c.x()) * 73856093) ^ (int64_t(c.y()) * 19349663) ^ (int64_t(c.z()) * 83492791);
  }
  static int64_t Key(const Eigen::Vector3f& p) { return Key(Cell(p)); }
  const std::vector<Eigen::Vector3f>& pts_;
  std::unordered_map<int64_t, std::vector<size_t>> cells_;
};

TEST(SessionSim, SubmapsLandOnTheWorldWithinTheNoiseModel) {
  const World w = testing::TestWorld();
  const fs::path dir = ScratchDir("submaps");
  WalkRunOptions o = SmallRun(3, 320, 240);
  o.ground_truth.spacing = 0.01;
  o.session.max_keyframes = 8;
  auto r = RunWalk(w, w, LoopWalk(), o, dir);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  auto world_ply = core::ReadPly(dir / "ground_truth" / "world.ply");
  ASSERT_TRUE(world_ply.ok()) << world_ply.status().ToString();
  const PointIndex index(world_ply->points);
  auto session = client::ReadBundle(dir);
  ASSERT_TRUE(session.ok()) << session.status().ToString();
  ASSERT_EQ(session->keyframes.size(), r->ground_truth.size());
  // world.ply covers the walked area plus a margin; compare the points inside it.
  Eigen::AlignedBox3f inner = GroundTruthBounds(w, r->ground_truth, o.ground_truth.margin);
  inner.min() += Eigen::Vector3f::Constant(0.05f);
  inner.max() -= Eigen::Vector3f::Constant(0.05f);
  std::vector<double> d;
  for (size_t k = 0; k < session->keyframes.size(); ++k) {
    const Eigen::Isometry3f T = r->ground_truth[k].pose.ToIsometry().cast<float>();
    for (const auto& p : session->keyframes[k].cloud) {
      if (inner.contains(T * p)) d.push_back(index.Nearest(T * p));
    }
  }
  ASSERT_GT(d.size(), 1000u);
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  EXPECT_LT(d[d.size() / 2], 0.015) << "median distance of submap points to world.ply ("
                                    << world_ply->points.size() << " points)";
  RecordProperty("submap_median_distance_m", std::to_string(d[d.size() / 2]));
  fs::remove_all(dir);
}

TEST(SessionSim, LabelsComeFromTheRoomsWalkedThrough) {
  const World w = testing::TestWorld();
  WalkSpec walk;
  walk.waypoints = {{1.0, 2.0}, {7.5, 2.0}};
  auto base = MakeBaseTrajectory(w, walk, {}, {});
  ASSERT_TRUE(base.ok()) << base.status().ToString();
  auto renderer = Renderer::Create(w);
  SessionSimOptions o;
  o.camera = DefaultThighCamera(32, 24);
  auto r = SimulateSession(**renderer, w, *base, o);
  ASSERT_TRUE(r.ok());
  const auto& v = r->session.header.vertices;
  EXPECT_EQ(v.front().label, "lab");
  EXPECT_EQ(v.back().label, "storage");
  int changes = 0;
  for (size_t i = 1; i < v.size(); ++i) changes += v[i].label != v[i - 1].label;
  EXPECT_EQ(changes, 1);
}

TEST(SessionSim, OdometryDriftsAFewPercentAndLoopsCloseTheWalk) {
  const World w = testing::TestWorld();
  auto base = MakeBaseTrajectory(w, LoopWalk(), {}, {});
  ASSERT_TRUE(base.ok()) << base.status().ToString();
  auto renderer = Renderer::Create(w);
  double drift_sum = 0;
  int loops = 0, wrong = 0;
  const int kSeeds = 6;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    SessionSimOptions o;
    o.camera = DefaultThighCamera(32, 24);
    o.seed = seed;
    o.loops.wrong_fraction = 0.3;  // make wrong ones frequent enough to see
    auto r = SimulateSession(**renderer, w, *base, o);
    ASSERT_TRUE(r.ok());
    const auto& h = r->session.header;
    // The estimate's end point against the truth, both relative to the first vertex.
    const Eigen::Isometry3d est =
        h.vertices.front().T_m_b.ToIsometry().inverse() * h.vertices.back().T_m_b.ToIsometry();
    const Eigen::Isometry3d truth = r->ground_truth.front().pose.ToIsometry().inverse() *
                                    r->ground_truth.back().pose.ToIsometry();
    drift_sum += (est.translation() - truth.translation()).norm() / r->path_length;
    for (const auto& e : h.edges) {
      if (e.kind != core::EdgeKind::kLoop) continue;
      ++loops;
      const double gap =
          (r->ground_truth[e.from].pose.translation - r->ground_truth[e.to].pose.translation)
              .norm();
      if (gap > 2.0) {
        ++wrong;  // a wrong loop joins a far-away place
      } else {
        EXPECT_GE(r->ground_truth[e.to].t - r->ground_truth[e.from].t, 10.0 - 1e-9);
        EXPECT_LT(gap, 1.0 + 1e-9);
      }
    }
    EXPECT_EQ(h.vertices.front().T_m_b.translation.norm(), 0.0);
  }
  const double mean_drift = drift_sum / kSeeds;
  EXPECT_GT(mean_drift, 0.003);
  EXPECT_LT(mean_drift, 0.08);
  EXPECT_GE(loops, kSeeds);  // the walk comes back along its first leg
  EXPECT_GT(wrong, 0);
  EXPECT_LT(wrong, loops);
}

TEST(SessionSim, SiftPnpRecoversTheRelativePoseOfTwoKeyframes) {
  const World w = testing::TestWorld();
  auto base = MakeBaseTrajectory(w, LoopWalk(), {}, {});
  ASSERT_TRUE(base.ok());
  SessionSimOptions o;
  o.camera = DefaultThighCamera(32, 24);
  const auto idx = SelectKeyframes(*base, o);
  ASSERT_GT(idx.size(), 6u);
  auto renderer = Renderer::Create(w);
  const core::CameraCalibration cam = DefaultThighCamera(640, 480);
  const Eigen::Isometry3d T_bc = cam.T_base_camera.ToIsometry();
  const Eigen::Isometry3d T_w_c1 = (*base)[idx[3]].pose.ToIsometry() * T_bc;
  const Eigen::Isometry3d T_w_c2 = (*base)[idx[4]].pose.ToIsometry() * T_bc;
  const RenderedView v1 = (*renderer)->Render(cam, T_w_c1, {}, 11);
  const RenderedView v2 = (*renderer)->Render(cam, T_w_c2, {}, 12);
  auto sift = cv::SIFT::create(1000);
  std::vector<cv::KeyPoint> k1, k2;
  cv::Mat d1, d2, g1, g2;
  cv::cvtColor(v1.color, g1, cv::COLOR_BGR2GRAY);
  cv::cvtColor(v2.color, g2, cv::COLOR_BGR2GRAY);
  sift->detectAndCompute(g1, cv::noArray(), k1, d1);
  sift->detectAndCompute(g2, cv::noArray(), k2, d2);
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_L2).knnMatch(d2, d1, knn, 2);
  std::vector<cv::Point3f> obj;
  std::vector<cv::Point2f> img;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance > 0.8f * m[1].distance) continue;
    const cv::Point2f p1 = k1[m[0].trainIdx].pt;
    const float z = v1.depth.at<float>(cvRound(p1.y), cvRound(p1.x));
    if (z <= 0) continue;
    obj.emplace_back((p1.x - cam.cx) * z / cam.fx, (p1.y - cam.cy) * z / cam.fy, z);
    img.push_back(k2[m[0].queryIdx].pt);
  }
  ASSERT_GT(obj.size(), 30u);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  ASSERT_TRUE(
      cv::solvePnPRansac(obj, img, K, cv::noArray(), rvec, tvec, false, 500, 2.0, 0.999, inliers));
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Isometry3d T_c2_c1 = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) T_c2_c1.linear()(i, j) = R.at<double>(i, j);
    T_c2_c1.translation()[i] = tvec.at<double>(i);
  }
  const Eigen::Isometry3d truth = T_w_c2.inverse() * T_w_c1;
  const double t_err = (T_c2_c1.translation() - truth.translation()).norm();
  const double r_err = Eigen::AngleAxisd(T_c2_c1.linear() * truth.linear().transpose()).angle();
  RecordProperty("pnp_translation_error_m", std::to_string(t_err));
  EXPECT_LT(t_err, 0.03) << inliers.size() << " inliers of " << obj.size();
  EXPECT_LT(r_err, 1.0 * M_PI / 180.0);
}

TEST(SessionSim, GroundTruthPosesLineUpWithTheVertices) {
  const World w = testing::TestWorld();
  WalkSpec walk;
  walk.waypoints = {{1.0, 1.0}, {3.5, 1.8}};
  const fs::path dir = ScratchDir("gt");
  auto r = RunWalk(w, w, walk, SmallRun(5), dir);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  auto gt = core::ReadTum(dir / "ground_truth" / "poses.txt");
  ASSERT_TRUE(gt.ok()) << gt.status().ToString();
  auto header = client::ReadBundleHeader(dir);
  ASSERT_TRUE(header.ok()) << header.status().ToString();
  ASSERT_EQ(gt->size(), header->vertices.size());
  for (size_t i = 0; i < gt->size(); ++i) {
    EXPECT_NEAR((*gt)[i].t, header->vertices[i].timestamp, 1e-6);
  }
  // The map frame starts at the first true pose: the first estimate maps onto it exactly.
  const Eigen::Isometry3d first = r->world_T_map * header->vertices[0].T_m_b.ToIsometry();
  EXPECT_LT((first.translation() - (*gt)[0].pose.translation).norm(), 1e-6);
  auto changes = core::ReadPly(dir / "ground_truth" / "changes.ply");
  ASSERT_TRUE(changes.ok()) << changes.status().ToString();
  EXPECT_TRUE(changes->points.empty());
  fs::remove_all(dir);
}

TEST(SessionSim, WalkAroundFurnitureStaysClearOfIt) {
  const World w = testing::TestWorld();
  // Straight through the table and the crate would be shortest.
  auto path = PlanPath(w, {{1.0, 2.8}, {5.3, 2.8}}, {});
  ASSERT_TRUE(path.ok()) << path.status().ToString();
  for (const auto& p : *path) {
    const bool under_table = std::abs(p.x() - 3) < 0.6 && std::abs(p.y() - 2.8) < 0.4;
    EXPECT_FALSE(under_table) << p.transpose();
  }
  EXPECT_FALSE(PlanPath(w, {{1.0, 2.8}, {30, 2.8}}, {}).ok());
}

}  // namespace
}  // namespace exomap::sim
