// The real-image check of issue 4: a database of the 48 V1_01_start frames plus the two
// loop-pair match frames; both loop-pair queries must rank their true match first.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "core/recognition/dbow2_yaml.h"
#include "core/recognition/keyframe_database.h"
#include "core/recognition/orb_features.h"
#include "core/recognition/vocabulary_training.h"
#include "tests/core/recognition/recognition_test_util.h"

namespace exomap::core::recognition {
namespace {

namespace fs = std::filesystem;
using testing::DataDir;

constexpr int64_t kMatch0 = 1000;  // vertex ids given to left_img_0 and left_img_2
constexpr int64_t kMatch2 = 1002;

struct EurocFrames {
  std::vector<cv::Mat> start_descriptors;  // the 48 V1_01_start left frames
  cv::Mat pair[4];                         // loop_pairs left_img_0..3
  bool ok = false;
};

const EurocFrames& Frames() {
  static const EurocFrames frames = [] {
    EurocFrames f;
    const fs::path start = DataDir() / "euroc_images" / "V1_01_start" / "cam0" / "data";
    const fs::path pairs = DataDir() / "euroc_images" / "loop_pairs";
    if (!fs::exists(start) || !fs::exists(pairs)) return f;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(start)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& p : files) {
      f.start_descriptors.push_back(
          ExtractOrb(cv::imread(p.string(), cv::IMREAD_GRAYSCALE))->descriptors);
    }
    for (int i = 0; i < 4; ++i) {
      const std::string name = "left_img_" + std::to_string(i) + ".png";
      const cv::Mat img = cv::imread((pairs / name).string(), cv::IMREAD_GRAYSCALE);
      if (img.empty()) return f;
      f.pair[i] = ExtractOrb(img)->descriptors;
    }
    f.ok = f.start_descriptors.size() == 48;
    return f;
  }();
  return frames;
}

// Indexes the 50 frames, queries img_1 and img_3, and checks both rank their match first.
void ExpectLoopPairsRankFirst(const Vocabulary& voc) {
  const EurocFrames& f = Frames();
  KeyframeDatabase db(voc.num_words());
  for (size_t i = 0; i < f.start_descriptors.size(); ++i) {
    ASSERT_TRUE(
        db.Add(0, static_cast<int64_t>(i), 0.1 * i, *voc.Transform(f.start_descriptors[i])).ok());
  }
  ASSERT_TRUE(db.Add(0, kMatch0, 113.5, *voc.Transform(f.pair[0])).ok());
  ASSERT_TRUE(db.Add(0, kMatch2, 127.5, *voc.Transform(f.pair[2])).ok());
  ASSERT_EQ(db.size(), 50u);
  for (const auto& [query, match] : {std::pair{1, kMatch0}, std::pair{3, kMatch2}}) {
    StatusOr<std::vector<QueryResult>> r =
        db.Query(*voc.Transform(f.pair[query]), 3, QueryFilter::All());
    ASSERT_TRUE(r.ok());
    ASSERT_FALSE(r->empty());
    EXPECT_EQ((*r)[0].vertex_id, match)
        << "query img_" << query << ": best " << (*r)[0].vertex_id << " (" << (*r)[0].score
        << "), second " << (r->size() > 1 ? (*r)[1].vertex_id : -1) << " ("
        << (r->size() > 1 ? (*r)[1].score : 0) << ")";
    if (r->size() > 1) {
      EXPECT_GT((*r)[0].score, (*r)[1].score);
    }
  }
}

TEST(EurocRecognitionTest, LoopPairsRankFirstWithVocabularyTrainedOnTheStartFrames) {
  if (!Frames().ok) {
    GTEST_SKIP() << "real data missing: " << DataDir() / "euroc_images"
                 << " (V1_01_start/cam0/data with 48 frames, loop_pairs/left_img_0..3.png; the "
                    "real-data folder, EXOMAP_DATA_DIR, see docs/benchmarks.md)";
  }
  VocabularyTrainingOptions options;  // k = 10, L = 4: up to 10,000 words
  StatusOr<VocabularyTrainingResult> r = TrainVocabulary(Frames().start_descriptors, options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectLoopPairsRankFirst(r->vocabulary);
}

TEST(EurocRecognitionTest, LoopPairsRankFirstWithKimeraVocabulary) {
  const fs::path voc = DataDir() / "vocabulary" / "kimera_small_voc_k9L3.yml.gz";
  if (const auto missing = exomap::testing::MissingData({voc}); !missing.empty()) GTEST_SKIP() << missing;
  if (!Frames().ok) {
    GTEST_SKIP() << "real data missing: " << DataDir() / "euroc_images"
                 << " (V1_01_start/cam0/data with 48 frames, loop_pairs/left_img_0..3.png; the "
                    "real-data folder, EXOMAP_DATA_DIR, see docs/benchmarks.md)";
  }
  StatusOr<Dbow2YamlResult> r = LoadDbow2YamlVocabulary(voc.string());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectLoopPairsRankFirst(r->vocabulary);
}

}  // namespace
}  // namespace exomap::core::recognition
