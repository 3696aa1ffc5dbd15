// Is the registration covariance honest? Registers pairs whose relative pose is known and
// reports the normalised estimation error (NEES, e^T S^-1 e with e the registration error in
// the covariance's right-perturbation convention) of the raw covariance, of the covariance
// the merge used before calibration (x25 and sigma floors) and of the calibrated one
// (MergeOptions' defaults). A consistent estimator has mean NEES 6 (3 per 3-D block).
//
// Sources, each split into a fit part and a held-out part:
//   euroc   the real EuRoC V1_01 images of the real-data folder (EXOMAP_DATA_DIR): the two
//           loop pairs (held out) and pairs of the 48 stereo frames at the start (the
//           first 24 frames fit, the last 24 held out), SGBM stereo depth, corrected truth.
//   sim     scenarios written by `exomap-sim scenario NAME --seed S --out DIR`: keyframe
//           pairs whose true poses are near each other (base within 1.5 m, optical axes
//           within 30 degrees), across sessions; --fit DIR / --test DIR (repeatable).
//
//   build/bench/covariance_bench --fit WORK/sim/human-2 --test WORK/sim/human-3
//       [--max-pairs 150] [--pairs-out pairs.tsv]
// With --merge DIR (repeatable) it also merges each scenario's sessions in order in process
// (MapMerger, a temporary SQLite store, vocabulary from the first session as the daemon
// trains it, MergeOptions defaults with --active-sessions N, 3 as the daemon's config) twice,
// with the covariances before calibration and with the calibrated ones, everything else
// equal, and prints the ATE of all sessions against the truth after one SE(3) alignment;
// each with the first session held whole and with only its first vertex held (PartGauge).
// Not a timing benchmark: it prints tables (a Google Benchmark main is not used).

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "client/bundle/bundle.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/tum.h"
#include "core/merge/keyframe_features.h"
#include "core/merge/map_merger.h"
#include "core/merge/merge_candidates.h"
#include "core/registration/features.h"
#include "core/registration/pnp_registration.h"
#include "core/registration/stereo_depth.h"
#include "import/euroc_rig.h"
#include "tests/core/merge/merge_test_world.h"
#include "tests/missing_data.h"
#include "sim/trajectory.h"

namespace exomap::core {
namespace {

namespace fs = std::filesystem;
namespace reg = registration;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// One registered pair with its true relative base pose.
struct PairSample {
  std::string source;  // "real-euroc-loop", "real-euroc-start", or scenario-seed
  bool fit = false;    // in the fit part (else held out)
  std::string what;    // which keyframes
  Vector6d error;      // Log of T_hat^-1 * T_true: (translation, rotation)
  reg::RegistrationResult today;       // registered with the options used before calibration
  reg::RegistrationResult calibrated;  // registered with MergeOptions' defaults
  double median_depth = 0;
};

// The registration error as the covariance's right perturbation: T_true = T_hat * E.
Vector6d RightError(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  const Eigen::Isometry3d e = estimate.inverse() * truth;
  const Eigen::AngleAxisd aa(e.rotation());
  Vector6d d;
  d << e.translation(), aa.axis() * aa.angle();
  return d;
}

// The options the merge registered with before the covariance was calibrated.
reg::RegistrationOptions OptionsBeforeCalibration() {
  reg::RegistrationOptions o;
  o.depth_stddev_coefficient = 0;
  o.pixel_variance_scale = 1;
  o.min_pixel_stddev = 0;
  return o;
}

// The merge's covariance before calibration: raw x 25, diagonal raised to 2 cm / 0.5 deg.
Matrix6d CovarianceBeforeCalibration(const reg::RegistrationResult& r) {
  return merge::InflatedCovariance(r.covariance_base, 25.0, 0.02, 0.0087);
}

// The merge's edge covariance with the defaults of MergeOptions.
Matrix6d CovarianceCalibrated(const reg::RegistrationResult& r) {
  const merge::MergeOptions o;
  return merge::InflatedCovariance(r.covariance_base, o.covariance_scale,
                                   o.min_translation_sigma, o.min_rotation_sigma);
}

// Median of the candidate depths of the inliers is not exported; this is the median of the
// candidate depth image's valid pixels, a proxy for how far the scene was.
double MedianDepth(const cv::Mat& depth) {
  std::vector<float> v;
  for (int r = 0; r < depth.rows; r += 4) {
    for (int c = 0; c < depth.cols; c += 4) {
      const float z = depth.at<float>(r, c);
      if (z > 0) v.push_back(z);
    }
  }
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Registers one pair with both option sets; false when either registration is rejected.
bool RegisterPair(const reg::ImageFeatures& query, const reg::PinholeCamera& query_camera,
                  const reg::ImageFeatures& candidate, const cv::Mat& depth,
                  const reg::PinholeCamera& candidate_camera, const Eigen::Isometry3d& truth,
                  PairSample* out) {
  const merge::MergeOptions defaults;
  out->today =
      reg::Register(query, query_camera, candidate, depth, candidate_camera, OptionsBeforeCalibration());
  out->calibrated =
      reg::Register(query, query_camera, candidate, depth, candidate_camera, defaults.registration);
  if (!out->today.ok() || !out->calibrated.ok()) return false;
  out->error = RightError(out->calibrated.T_base, truth);
  out->median_depth = MedianDepth(depth);
  return true;
}

// ---------------------------------------------------------------- real EuRoC V1_01 pairs

// Ground-truth body poses keyed by time in milliseconds (EuRoC stamps are whole ms); empty
// when the file cannot be read.
std::map<int64_t, Eigen::Isometry3d> TruthByMs(const fs::path& file) {
  std::map<int64_t, Eigen::Isometry3d> poses;
  auto read = core::ReadTum(file);
  if (!read.ok()) return poses;
  for (const core::StampedPose& p : *read) poses[std::llround(p.t * 1000.0)] = p.pose.ToIsometry();
  return poses;
}

// A stereo frame ready to be candidate (features + depth) or query (features).
struct StereoFrame {
  int64_t ms = 0;
  reg::ImageFeatures features;
  cv::Mat depth;
};

bool MakeFrame(const cv::Mat& left, const cv::Mat& right, const reg::StereoRectification& rect,
               int64_t ms, StereoFrame* out) {
  auto depth = reg::ComputeStereoDepth(left, right, rect);
  if (!depth.ok()) return false;
  auto features = reg::ExtractSift(depth->left_rectified);
  if (!features.ok()) return false;
  out->ms = ms;
  out->features = std::move(*features);
  out->depth = depth->depth;
  return true;
}

// The real pairs; prints why and returns none when the real data is missing.
std::vector<PairSample> EurocPairs() {
  const fs::path data = exomap::testing::RealData();
  const fs::path start = data / "euroc_images" / "V1_01_start";
  const fs::path loops = data / "euroc_images" / "loop_pairs";
  const fs::path gt_file = data / "euroc_groundtruth" / "V1_01_easy.txt";
  const std::string missing = exomap::testing::MissingData(
      {start / "cam0" / "sensor.yaml", loops / "left_img_0.png", gt_file});
  if (!missing.empty()) {
    std::fprintf(stderr, "euroc: skipped, %s\n", missing.c_str());
    return {};
  }
  core::StatusOr<reg::StereoCalibration> calib = import::ReadEurocRig(start);
  if (!calib.ok()) {
    std::fprintf(stderr, "euroc: skipped, %s\n", calib.status().message().c_str());
    return {};
  }
  auto rect = reg::BuildStereoRectification(*calib);
  if (!rect.ok()) return {};
  const reg::PinholeCamera& cam = rect->rectified_left;
  const auto gt = TruthByMs(gt_file);
  auto body_relative = [&](int64_t cand_ms, int64_t query_ms, Eigen::Isometry3d* T) {
    if (!gt.count(cand_ms) || !gt.count(query_ms)) return false;
    *T = gt.at(cand_ms).inverse() * gt.at(query_ms);
    return true;
  };
  std::vector<PairSample> out;

  // The two loop closures (held out).
  const int64_t loop_ms[4] = {1403715386762, 1403715288312, 1403715400762, 1403715400262};
  auto read = [&](const char* side, int i) {
    return cv::imread((loops / (std::string(side) + "_img_" + std::to_string(i) + ".png")).string(),
                      cv::IMREAD_GRAYSCALE);
  };
  for (int pair = 0; pair < 2; ++pair) {
    const int c = 2 * pair, q = 2 * pair + 1;
    StereoFrame cand, query;
    if (!MakeFrame(read("left", c), read("right", c), *rect, loop_ms[c], &cand) ||
        !MakeFrame(read("left", q), read("right", q), *rect, loop_ms[q], &query)) {
      continue;
    }
    Eigen::Isometry3d truth;
    if (!body_relative(cand.ms, query.ms, &truth)) continue;
    PairSample s;
    s.source = "real-euroc-loop";
    s.what = "img_" + std::to_string(c) + "<-img_" + std::to_string(q);
    if (RegisterPair(query.features, cam, cand.features, cand.depth, cam, truth, &s)) {
      out.push_back(std::move(s));
    }
  }

  // The start frames: candidate i, query i + 2..8 frames later (0.2-0.8 s), same half.
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(start / "cam0" / "data")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<StereoFrame> frames(files.size());
  std::vector<bool> ok(files.size(), false);
  for (size_t i = 0; i < files.size(); ++i) {
    const int64_t ns = std::stoll(files[i].stem().string());
    const cv::Mat left = cv::imread(files[i].string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat right = cv::imread(
        (start / "cam1" / "data" / files[i].filename()).string(), cv::IMREAD_GRAYSCALE);
    ok[i] = MakeFrame(left, right, *rect, (ns + 500000) / 1000000, &frames[i]);
  }
  const size_t half = files.size() / 2;
  for (size_t i = 0; i < files.size(); ++i) {
    for (size_t step : {2, 4, 8}) {
      const size_t j = i + step;
      if (j >= files.size() || (i < half) != (j < half) || !ok[i] || !ok[j]) continue;
      Eigen::Isometry3d truth;
      if (!body_relative(frames[i].ms, frames[j].ms, &truth)) continue;
      PairSample s;
      s.source = "real-euroc-start";
      s.fit = i < half;
      s.what = std::to_string(i) + "<-" + std::to_string(j);
      if (RegisterPair(frames[j].features, cam, frames[i].features, frames[i].depth, cam, truth,
                       &s)) {
        out.push_back(std::move(s));
      }
    }
  }
  return out;
}

// ---------------------------------------------------------------- simulated pairs

// One simulated session: its header, the true base pose of each vertex (world frame).
struct SimSession {
  fs::path dir;
  SessionHeader header;
  std::vector<Eigen::Isometry3d> truth;  // per header.vertices[i]
};

StatusOr<SimSession> ReadSimSession(const fs::path& dir) {
  SimSession s;
  s.dir = dir;
  auto header = client::ReadBundleHeader(dir);
  if (!header.ok()) return header.status();
  s.header = std::move(*header);
  auto gt = core::ReadTum(dir / "ground_truth" / "poses.txt");
  if (!gt.ok()) return gt.status();
  for (const Vertex& v : s.header.vertices) {
    auto best = std::min_element(gt->begin(), gt->end(), [&](const auto& a, const auto& b) {
      return std::abs(a.t - v.timestamp) < std::abs(b.t - v.timestamp);
    });
    if (best == gt->end() || std::abs(best->t - v.timestamp) > 0.02) {
      return NotFound("no ground truth within 20 ms of a vertex of " + dir.string());
    }
    s.truth.push_back(best->pose.ToIsometry());
  }
  return s;
}

// A keyframe's registration inputs, read from its bundle as the merge would store them.
struct SimKeyframe {
  reg::ImageFeatures features;
  cv::Mat depth;
};

StatusOr<SimKeyframe> LoadSimKeyframe(const SimSession& s, size_t index) {
  const Vertex& v = s.header.vertices[index];
  auto kf = client::ReadBundleKeyframe(s.dir, s.header, v.id);
  if (!kf.ok()) return kf.status();
  auto blobs = merge::ExtractFeatureBlobs(kf->color_png, merge::FeatureOptions{},
                                          "vertex " + std::to_string(v.id));
  if (!blobs.ok()) return blobs.status();
  auto features = reg::DeserializeFeatures(blobs->sift);
  if (!features.ok()) return features.status();
  cv::Mat buf(1, static_cast<int>(kf->depth_png.size()), CV_8U, kf->depth_png.data());
  auto depth = reg::DepthFromUint16(cv::imdecode(buf, cv::IMREAD_UNCHANGED),
                                    s.header.camera.depth_scale);
  if (!depth.ok()) return depth.status();
  return SimKeyframe{std::move(*features), std::move(*depth)};
}

// Candidate keyframe pairs whose true poses nearly coincide: for each query keyframe the
// nearest keyframe of each earlier session and of its own session at least 20 s before it
// (a loop closure), evenly thinned to max_pairs.
struct PairIndex {
  size_t cand_session, cand, query_session, query;
};

std::vector<PairIndex> NearPairs(const std::vector<SimSession>& sessions, size_t max_pairs) {
  std::vector<PairIndex> all;
  for (size_t b = 0; b < sessions.size(); ++b) {
    const SimSession& qs = sessions[b];
    const Eigen::Isometry3d T_bc = Eigen::Isometry3d(qs.header.camera.T_base_camera.ToIsometry());
    for (size_t q = 0; q < qs.truth.size(); ++q) {
      const Eigen::Isometry3d wq = qs.truth[q] * T_bc;
      for (size_t a = 0; a <= b; ++a) {
        const SimSession& cs = sessions[a];
        const Eigen::Isometry3d T_bc_a = cs.header.camera.T_base_camera.ToIsometry();
        double best = 1e9;
        size_t best_p = 0;
        for (size_t p = 0; p < cs.truth.size(); ++p) {
          if (a == b && cs.header.vertices[p].timestamp > qs.header.vertices[q].timestamp - 20) {
            continue;
          }
          const Eigen::Isometry3d wp = cs.truth[p] * T_bc_a;
          const double d = (qs.truth[q].translation() - cs.truth[p].translation()).norm();
          const double cosang = wq.rotation().col(2).dot(wp.rotation().col(2));
          if (d < 1.5 && cosang > std::cos(30.0 * M_PI / 180) && d < best) {
            best = d;
            best_p = p;
          }
        }
        if (best < 1e9) all.push_back({a, best_p, b, q});
      }
    }
  }
  if (all.size() <= max_pairs) return all;
  std::vector<PairIndex> thinned;
  for (size_t k = 0; k < max_pairs; ++k) thinned.push_back(all[k * all.size() / max_pairs]);
  return thinned;
}

// The registered near pairs of one scenario folder (scenario.json lists its sessions).
std::vector<PairSample> SimPairs(const fs::path& dir, bool fit, size_t max_pairs) {
  std::ifstream in(dir / "scenario.json");
  if (!in) {
    std::fprintf(stderr, "%s: no scenario.json\n", dir.c_str());
    return {};
  }
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  const std::string name =
      j.value("scenario", std::string("sim")) + "-" + std::to_string(j.value("seed", 0));
  std::vector<SimSession> sessions;
  for (const auto& s : j["sessions"]) {
    auto session = ReadSimSession(dir / s["dir"].get<std::string>());
    if (!session.ok()) {
      std::fprintf(stderr, "%s: %s\n", dir.c_str(), session.status().ToString().c_str());
      return {};
    }
    sessions.push_back(std::move(*session));
  }
  const std::vector<PairIndex> pairs = NearPairs(sessions, max_pairs);
  std::map<std::pair<size_t, size_t>, SimKeyframe> cache;
  auto keyframe = [&](size_t s, size_t i) -> const SimKeyframe* {
    auto it = cache.find({s, i});
    if (it != cache.end()) return &it->second;
    auto kf = LoadSimKeyframe(sessions[s], i);
    if (!kf.ok()) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), kf.status().ToString().c_str());
      return nullptr;
    }
    return &cache.emplace(std::make_pair(s, i), std::move(*kf)).first->second;
  };
  std::vector<PairSample> out;
  int rejected = 0;
  for (const PairIndex& p : pairs) {
    const SimKeyframe* cand = keyframe(p.cand_session, p.cand);
    const SimKeyframe* query = keyframe(p.query_session, p.query);
    if (!cand || !query) continue;
    const SimSession& cs = sessions[p.cand_session];
    const SimSession& qs = sessions[p.query_session];
    PairSample s;
    s.source = name;
    s.fit = fit;
    s.what = cs.header.name + ":" + std::to_string(cs.header.vertices[p.cand].id) + "<-" +
             qs.header.name + ":" + std::to_string(qs.header.vertices[p.query].id);
    const Eigen::Isometry3d truth = cs.truth[p.cand].inverse() * qs.truth[p.query];
    if (RegisterPair(query->features, reg::PinholeCamera::FromCalibration(qs.header.camera),
                     cand->features, cand->depth,
                     reg::PinholeCamera::FromCalibration(cs.header.camera), truth, &s)) {
      out.push_back(std::move(s));
    } else {
      ++rejected;
    }
  }
  std::fprintf(stderr, "%s: %zu near pairs, %zu registered, %d rejected\n", name.c_str(),
               pairs.size(), out.size(), rejected);
  return out;
}

// ---------------------------------------------------------------- statistics

double Nees(const Vector6d& e, const Matrix6d& cov, int from, int n) {
  const Eigen::VectorXd v = e.segment(from, n);
  const Eigen::MatrixXd c = cov.block(from, from, n, n);
  return v.dot(c.ldlt().solve(v));
}

struct Summary {
  double mean = 0, median = 0, p90 = 0;
};

Summary Summarise(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  s.median = v[v.size() / 2];
  s.p90 = v[std::min(v.size() - 1, static_cast<size_t>(0.9 * v.size()))];
  return s;
}

// Prints one row per covariance kind for a group of pairs.
void PrintGroup(const std::string& label, const std::vector<const PairSample*>& group) {
  if (group.empty()) return;
  struct Kind {
    const char* name;
    Matrix6d (*cov)(const PairSample&);
  };
  const Kind kinds[] = {
      {"raw", [](const PairSample& p) { return p.today.covariance_base; }},
      {"before (x25+floors)",
       [](const PairSample& p) { return CovarianceBeforeCalibration(p.today); }},
      {"calibrated", [](const PairSample& p) { return CovarianceCalibrated(p.calibrated); }},
  };
  std::vector<double> et, er;
  for (const PairSample* p : group) {
    et.push_back(p->error.head<3>().norm());
    er.push_back(p->error.tail<3>().norm() * 180 / M_PI);
  }
  const Summary st = Summarise(et), sr = Summarise(er);
  auto gross = [](const PairSample& p) {
    return p.error.head<3>().norm() > 0.1 || p.error.tail<3>().norm() > 2 * M_PI / 180;
  };
  int n_gross = 0;
  for (const PairSample* p : group) n_gross += gross(*p);
  std::printf(
      "%-24s | %4zu pairs (%d gross: > 10 cm or 2 deg) | error median %.1f mm / %.2f deg, "
      "p90 %.1f mm / %.2f deg\n",
      label.c_str(), group.size(), n_gross, 1000 * st.median, sr.median, 1000 * st.p90, sr.p90);
  for (const Kind& k : kinds) {
    std::vector<double> n6, n3t, n3r, n6_fine;
    for (const PairSample* p : group) {
      const Matrix6d c = k.cov(*p);
      n6.push_back(Nees(p->error, c, 0, 6));
      if (!gross(*p)) n6_fine.push_back(n6.back());
      n3t.push_back(Nees(p->error, c, 0, 3));
      n3r.push_back(Nees(p->error, c, 3, 3));
    }
    const Summary a = Summarise(n6), b = Summarise(n3t), c = Summarise(n3r);
    std::printf(
        "  %-20s | NEES 6-D %8.1f %7.1f %8.1f (no gross %6.1f) | t 3-D %8.1f %7.1f %8.1f | "
        "r 3-D %8.1f %7.1f %8.1f\n",
        k.name, a.mean, a.median, a.p90, Summarise(n6_fine).mean, b.mean, b.median, b.p90,
        c.mean, c.median, c.p90);
  }
}

// Per-pair figures for offline analysis: error, raw covariance (upper triangle), the
// calibrated registration's covariance, inliers, rms, median scene depth.
void WritePairs(const fs::path& file, const std::vector<PairSample>& pairs) {
  std::ofstream out(file);
  out << "source\tfit\twhat\tinliers\trms_px\tmedian_depth\terror6\traw21\tcalibrated21\n";
  auto upper = [&](const Matrix6d& m) {
    for (int i = 0; i < 6; ++i)
      for (int j = i; j < 6; ++j) out << (i || j ? "," : "") << m(i, j);
  };
  for (const PairSample& p : pairs) {
    out << p.source << '\t' << p.fit << '\t' << p.what << '\t' << p.calibrated.inliers << '\t'
        << p.calibrated.diagnostics.rms_reprojection_px << '\t' << p.median_depth << '\t';
    for (int i = 0; i < 6; ++i) out << (i ? "," : "") << p.error(i);
    out << '\t';
    upper(p.today.covariance_base);
    out << '\t';
    upper(p.calibrated.covariance_base);
    out << '\n';
  }
}


// ---------------------------------------------------------------- merges, before and after

// The merge options with the edge covariances as they were before calibration.
merge::MergeOptions WithCovarianceBeforeCalibration(merge::MergeOptions o) {
  o.registration.pixel_variance_scale = 1;
  o.registration.min_pixel_stddev = 0;
  o.covariance_scale = 25;
  o.min_translation_sigma = 0.02;
  o.min_rotation_sigma = 0.0087;
  return o;
}

// A scenario's sessions stored with features and BoW, and each vertex's true position.
struct MergeFixture {
  std::unique_ptr<merge::testing::TempStore> store;
  std::vector<std::string> ids, names;
  std::vector<std::vector<Vertex>> vertices;
  std::vector<std::vector<Eigen::Vector3d>> truth;
  recognition::Vocabulary vocabulary;
};

StatusOr<MergeFixture> LoadMergeFixture(const fs::path& dir) {
  std::ifstream in(dir / "scenario.json");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) return NotFound(dir.string() + ": no readable scenario.json");
  MergeFixture f;
  auto store = merge::testing::OpenTempStore("covariance_bench");
  if (!store.ok()) return store.status();
  f.store = std::move(*store);
  SessionStore& st = *f.store->store;
  for (const auto& s : j["sessions"]) {
    const fs::path bundle = dir / s["dir"].get<std::string>();
    auto session = client::ReadBundle(bundle);
    if (!session.ok()) return session.status();
    auto sim = ReadSimSession(bundle);
    if (!sim.ok()) return sim.status();
    std::vector<Eigen::Vector3d> truth;
    for (const Eigen::Isometry3d& T : sim->truth) truth.push_back(T.translation());
    f.ids.push_back(session->header.id);
    f.names.push_back(session->header.name);
    f.vertices.push_back(session->header.vertices);
    f.truth.push_back(std::move(truth));
    auto put = st.PutSession(*session, "digest-" + session->header.id);
    if (!put.ok()) return put.status();
    auto features = merge::ComputeKeyframeFeatures(st, session->header.id, nullptr);
    if (!features.ok()) return features.status();
  }
  auto vocabulary = merge::TrainVocabularyFromSessions(st, {f.ids[0]}, {});
  if (!vocabulary.ok()) return vocabulary.status();
  f.vocabulary = std::move(*vocabulary);
  for (const std::string& id : f.ids) {
    auto bow = merge::ComputeKeyframeFeatures(st, id, &f.vocabulary);
    if (!bow.ok()) return bow.status();
  }
  return f;
}

// Merges every session in order; prints the sessions' states and the ATE of all sessions.
void MergeAndReport(MergeFixture& f, const std::string& label, const merge::MergeOptions& options) {
  SessionStore& st = *f.store->store;
  merge::MapMerger merger;
  if (!merger.Rebuild(st, MapState{}, f.vocabulary).ok()) {
    std::printf("  %-12s rebuild failed\n", label.c_str());
    return;
  }
  MapState state;
  std::string states;
  int edges = 0, loops = 0;
  for (size_t i = 0; i < f.ids.size(); ++i) {
    auto r = merger.Merge(st, state, f.ids[i], options);
    if (!r.ok() || !r->accepted || !merger.Commit(*r).ok()) {
      states += " " + f.names[i] + ":refused";
      continue;
    }
    states += " " + f.names[i] + ":" + SessionStateName(r->session_state);
    edges += r->diagnostics.edges_added;
    loops += r->diagnostics.loop_edges_added;
    state = r->state;
  }
  std::vector<Eigen::Vector3d> est, gt;
  for (size_t s = 0; s < f.ids.size(); ++s) {
    for (size_t i = 0; i < f.vertices[s].size(); ++i) {
      auto it = state.poses.find({f.ids[s], f.vertices[s][i].id});
      if (it == state.poses.end()) continue;
      est.push_back(it->second.translation);
      gt.push_back(f.truth[s][i]);
    }
  }
  auto alignment = AlignPoints(est, gt, false);
  double sum = 0;
  for (size_t k = 0; alignment.ok() && k < est.size(); ++k) {
    sum += (alignment->T_gt_est * est[k] - gt[k]).squaredNorm();
  }
  std::printf("  %-36s ATE %.4f m over %zu poses, %d inter-session + %d loop edges;%s\n",
              label.c_str(), est.empty() ? NAN : std::sqrt(sum / est.size()), est.size(), edges,
              loops, states.c_str());
}

void CompareMerges(const fs::path& dir, int active_sessions) {
  auto f = LoadMergeFixture(dir);
  if (!f.ok()) {
    std::printf("%s: %s\n", dir.c_str(), f.status().ToString().c_str());
    return;
  }
  std::printf("merge %s (active_sessions %d)\n", dir.c_str(), active_sessions);
  for (PartGauge gauge : {PartGauge::kWholeSession, PartGauge::kFirstVertex}) {
    merge::MergeOptions calibrated;
    calibrated.active_sessions = active_sessions;
    calibrated.gauge = gauge;
    const std::string g = gauge == PartGauge::kWholeSession ? "whole-session gauge, "
                                                             : "first-vertex gauge, ";
    MergeAndReport(*f, g + "before", WithCovarianceBeforeCalibration(calibrated));
    MergeAndReport(*f, g + "calibrated", calibrated);
  }
}

int Main(int argc, char** argv) {
  std::vector<fs::path> fit_dirs, test_dirs, merge_dirs;
  int active_sessions = 3;
  size_t max_pairs = 150;
  fs::path pairs_out;
  bool real = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--fit") {
      fit_dirs.push_back(next());
    } else if (a == "--test") {
      test_dirs.push_back(next());
    } else if (a == "--max-pairs") {
      max_pairs = std::stoul(next());
    } else if (a == "--pairs-out") {
      pairs_out = next();
    } else if (a == "--merge") {
      merge_dirs.push_back(next());
    } else if (a == "--active-sessions") {
      active_sessions = std::stoi(next());
    } else if (a == "--no-real") {
      real = false;
    } else {
      std::fprintf(stderr,
                   "usage: covariance_bench [--fit DIR]... [--test DIR]... [--max-pairs N] "
                   "[--pairs-out FILE] [--no-real] [--merge DIR]... [--active-sessions N]\n");
      return 2;
    }
  }
  std::vector<PairSample> pairs;
  if (real) pairs = EurocPairs();
  for (const fs::path& d : fit_dirs) {
    for (PairSample& p : SimPairs(d, true, max_pairs)) pairs.push_back(std::move(p));
  }
  for (const fs::path& d : test_dirs) {
    for (PairSample& p : SimPairs(d, false, max_pairs)) pairs.push_back(std::move(p));
  }
  if (!pairs_out.empty()) WritePairs(pairs_out, pairs);

  std::printf(
      "NEES: mean median p90 (consistent: 6-D mean 6, median 5.3, p90 10.6; 3-D mean 3, "
      "median 2.4, p90 6.3); 'no gross': the mean without the pairs more than 10 cm or 2 deg "
      "off\n");
  std::map<std::string, std::vector<const PairSample*>> groups;
  for (const PairSample& p : pairs) {
    groups[p.source + (p.fit ? " (fit)" : " (held out)")].push_back(&p);
    groups[std::string(p.source.rfind("real-", 0) == 0 ? "all real" : "all sim") +
           (p.fit ? " (fit)" : " (held out)")]
        .push_back(&p);
  }
  for (const auto& [label, group] : groups) PrintGroup(label, group);
  for (const fs::path& d : merge_dirs) CompareMerges(d, active_sessions);
  return 0;
}

}  // namespace
}  // namespace exomap::core

int main(int argc, char** argv) { return exomap::core::Main(argc, argv); }
