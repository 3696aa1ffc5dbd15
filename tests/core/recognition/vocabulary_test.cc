#include "core/recognition/vocabulary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numeric>

#include "core/common/blob_header.h"
#include "core/recognition/orb_features.h"
#include "core/recognition/vocabulary_training.h"
#include "tests/core/recognition/recognition_test_util.h"

namespace exomap::core::recognition {
namespace {

using testing::TexturedImage;

// ORB descriptors of a few synthetic images, computed once.
const std::vector<cv::Mat>& TrainingDescriptors() {
  static const std::vector<cv::Mat> descriptors = [] {
    std::vector<cv::Mat> out;
    for (uint64_t seed = 10; seed < 18; ++seed)
      out.push_back(ExtractOrb(TexturedImage(seed))->descriptors);
    return out;
  }();
  return descriptors;
}

VocabularyTrainingOptions SmallOptions() {
  VocabularyTrainingOptions o;
  o.k = 6;
  o.levels = 3;
  return o;
}

TEST(VocabularyTest, TrainingIsDeterministicForASeed) {
  StatusOr<VocabularyTrainingResult> a = TrainVocabulary(TrainingDescriptors(), SmallOptions());
  StatusOr<VocabularyTrainingResult> b = TrainVocabulary(TrainingDescriptors(), SmallOptions());
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->vocabulary.Serialize(), b->vocabulary.Serialize());
  VocabularyTrainingOptions other = SmallOptions();
  other.seed = 99;
  StatusOr<VocabularyTrainingResult> c = TrainVocabulary(TrainingDescriptors(), other);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(a->vocabulary.Serialize(), c->vocabulary.Serialize());
}

TEST(VocabularyTest, TreeHasAtMostKToTheLWordsAndUsesMostOfThem) {
  StatusOr<VocabularyTrainingResult> r = TrainVocabulary(TrainingDescriptors(), SmallOptions());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->num_images, 8);
  EXPECT_LE(r->vocabulary.num_words(), 216u);
  EXPECT_GT(r->vocabulary.num_words(), 150u);  // ~7000 descriptors fill the tree
  EXPECT_EQ(r->vocabulary.k(), 6);
  EXPECT_EQ(r->vocabulary.levels(), 3);
}

TEST(VocabularyTest, TrainingLeavesTheCallersDescriptorsUntouched) {
  std::vector<cv::Mat> copies;
  for (const cv::Mat& d : TrainingDescriptors()) copies.push_back(d.clone());
  ASSERT_TRUE(TrainVocabulary(TrainingDescriptors(), SmallOptions()).ok());
  for (size_t i = 0; i < copies.size(); ++i) {
    EXPECT_EQ(cv::norm(copies[i], TrainingDescriptors()[i], cv::NORM_HAMMING), 0) << i;
  }
}

TEST(VocabularyTest, WordCentresAreCloseToTheirDescriptors) {
  StatusOr<VocabularyTrainingResult> r = TrainVocabulary(TrainingDescriptors(), SmallOptions());
  ASSERT_TRUE(r.ok());
  const cv::Mat& d = TrainingDescriptors()[0];
  double to_word = 0, to_other = 0;
  for (int i = 0; i < d.rows; ++i) {
    const Descriptor256 x = DescriptorFromBytes(d.ptr<uint8_t>(i));
    const uint32_t w = r->vocabulary.WordOf(x.data());
    const uint32_t other = (w + r->vocabulary.num_words() / 2) % r->vocabulary.num_words();
    to_word += HammingDistance(x.data(), r->vocabulary.WordDescriptor(w).data());
    to_other += HammingDistance(x.data(), r->vocabulary.WordDescriptor(other).data());
  }
  EXPECT_LT(to_word, 0.75 * to_other);
}

TEST(VocabularyTest, TransformIsNormalisedAndScoresItselfOne) {
  StatusOr<VocabularyTrainingResult> r = TrainVocabulary(TrainingDescriptors(), SmallOptions());
  ASSERT_TRUE(r.ok());
  StatusOr<BowVector> v = r->vocabulary.Transform(TrainingDescriptors()[2]);
  ASSERT_TRUE(v.ok());
  ASSERT_FALSE(v->empty());
  double sum = 0;
  for (size_t i = 0; i < v->size(); ++i) {
    sum += (*v)[i].weight;
    if (i > 0) {
      EXPECT_LT((*v)[i - 1].word, (*v)[i].word);
    }
  }
  EXPECT_NEAR(sum, 1.0, 1e-5);
  EXPECT_NEAR(L1Score(*v, *v), 1.0, 1e-6);
  StatusOr<BowVector> unseen = r->vocabulary.Transform(ExtractOrb(TexturedImage(77))->descriptors);
  ASSERT_TRUE(unseen.ok());
  EXPECT_LT(L1Score(*v, *unseen), 0.5);
  EXPECT_TRUE(r->vocabulary.Transform(cv::Mat())->empty());
  EXPECT_EQ(r->vocabulary.Transform(cv::Mat(3, 16, CV_8U)).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(Vocabulary().Transform(TrainingDescriptors()[0]).status().code(),
            StatusCode::kFailedPrecondition);
}

TEST(VocabularyTest, SerialisedVocabularyRoundTrips) {
  StatusOr<VocabularyTrainingResult> r = TrainVocabulary(TrainingDescriptors(), SmallOptions());
  ASSERT_TRUE(r.ok());
  const std::string blob = r->vocabulary.Serialize();
  StatusOr<Vocabulary> back = Vocabulary::Deserialize(blob);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->Serialize(), blob);
  EXPECT_EQ(*back->Transform(TrainingDescriptors()[1]),
            *r->vocabulary.Transform(TrainingDescriptors()[1]));

  const std::string path =
      (std::filesystem::temp_directory_path() / "exomap_vocabulary_test.voc").string();
  ASSERT_TRUE(r->vocabulary.SaveToFile(path).ok());
  StatusOr<Vocabulary> loaded = Vocabulary::LoadFromFile(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->Serialize(), blob);
  EXPECT_EQ(Vocabulary::LoadFromFile(path).status().code(), StatusCode::kNotFound);
}

TEST(VocabularyTest, CorruptVocabularyIsDataLoss) {
  StatusOr<VocabularyTrainingResult> r = TrainVocabulary(TrainingDescriptors(), SmallOptions());
  ASSERT_TRUE(r.ok());
  std::string blob = r->vocabulary.Serialize();
  std::string flipped = blob;
  flipped[60] ^= 1;
  EXPECT_EQ(Vocabulary::Deserialize(flipped).status().code(), StatusCode::kDataLoss);
  EXPECT_EQ(Vocabulary::Deserialize(blob.substr(0, blob.size() / 2)).status().code(),
            StatusCode::kDataLoss);
  EXPECT_EQ(Vocabulary::Deserialize("EXOVOCAB").status().code(), StatusCode::kDataLoss);
  std::string flipped_weight = blob;
  flipped_weight[blob.size() - 2] ^= 1;
  const Status status = Vocabulary::Deserialize(flipped_weight).status();
  EXPECT_EQ(status.code(), StatusCode::kDataLoss);
  EXPECT_NE(status.message().find("exomap vocabulary: CRC mismatch"), std::string::npos)
      << status.message();
}

TEST(VocabularyTest, VocabularyStoredByAnEarlierReleaseReadsTheSame) {
  StatusOr<VocabularyTrainingResult> r = TrainVocabulary(TrainingDescriptors(), SmallOptions());
  ASSERT_TRUE(r.ok());
  const std::string blob = r->vocabulary.Serialize();
  // Version 1: "EXOVOCAB", version 1, then the same body (k, L, weighting, scoring, counts,
  // arrays) that version 2 puts behind its 20-byte header, then a CRC-32 of all of that.
  const uint32_t one = 1;
  std::string old = "EXOVOCAB" + std::string(reinterpret_cast<const char*>(&one), 4) +
                    blob.substr(20);
  const uint32_t crc = Crc32(old);
  old.append(reinterpret_cast<const char*>(&crc), 4);
  StatusOr<Vocabulary> back = Vocabulary::Deserialize(old);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->Serialize(), blob);
  EXPECT_EQ(*back->Transform(TrainingDescriptors()[1]),
            *r->vocabulary.Transform(TrainingDescriptors()[1]));
  old[40] ^= 1;
  EXPECT_EQ(Vocabulary::Deserialize(old).status().code(), StatusCode::kDataLoss);
}

// root -> {a, b}, a -> {leaf 0, leaf 1}, b is leaf 2: a tree built by hand.
VocabularyTree HandTree() {
  VocabularyTree t;
  t.k = 2;
  t.levels = 2;
  t.parent = {0, 0, 0, 1, 1};
  Descriptor256 zero{}, ones{~0ull, ~0ull, ~0ull, ~0ull}, low{~0ull, 0, 0, 0};
  t.descriptor = {zero, zero, ones, zero, low};
  t.word_id = {-1, -1, 2, 0, 1};
  t.weight = {0, 0, 1, 1, 1};
  return t;
}

TEST(VocabularyTest, HandBuiltTreeDescendsToNearestChild) {
  StatusOr<Vocabulary> v = Vocabulary::FromTree(HandTree());
  ASSERT_TRUE(v.ok()) << v.status().ToString();
  EXPECT_EQ(v->num_words(), 3u);
  const Descriptor256 near_zero{1, 0, 0, 0}, near_low{~0ull, 1, 0, 0},
      near_ones{~0ull, ~0ull, ~0ull, 7};
  EXPECT_EQ(v->WordOf(near_zero.data()), 0u);
  EXPECT_EQ(v->WordOf(near_low.data()), 1u);
  EXPECT_EQ(v->WordOf(near_ones.data()), 2u);
}

TEST(VocabularyTest, IdfWeightsFollowDocumentFrequency) {
  StatusOr<Vocabulary> v = Vocabulary::FromTree(HandTree());
  ASSERT_TRUE(v.ok());
  const auto image = [](std::vector<uint64_t> first_words) {
    cv::Mat m(static_cast<int>(first_words.size()), 32, CV_8U, cv::Scalar(0));
    for (int i = 0; i < m.rows; ++i) std::memcpy(m.ptr(i), &first_words[i], 8);
    return m;
  };
  // Word 0 (descriptor zero) in all 4 images, word 1 (low) in 2, word 2 (ones) in none.
  const std::vector<cv::Mat> images = {image({0, ~0ull}), image({0, ~0ull}), image({0}),
                                       image({0, 0})};
  ASSERT_TRUE(v->SetIdfWeights(images).ok());
  EXPECT_FLOAT_EQ(v->WordWeight(0), 0.0f);  // a stop word: in every image
  EXPECT_FLOAT_EQ(v->WordWeight(1), static_cast<float>(std::log(2.0)));
  EXPECT_FLOAT_EQ(v->WordWeight(2), 0.0f);
  StatusOr<BowVector> bow = v->Transform(images[0]);
  ASSERT_TRUE(bow.ok());
  ASSERT_EQ(bow->size(), 1u);  // the stop word is dropped
  EXPECT_EQ((*bow)[0].word, 1u);
}

TEST(VocabularyTest, MalformedTreesAreRejected) {
  VocabularyTree t = HandTree();
  t.word_id[4] = 0;  // repeated word id
  EXPECT_EQ(Vocabulary::FromTree(t).status().code(), StatusCode::kInvalidArgument);
  t = HandTree();
  t.parent = {0, 3, 0, 1, 1};  // 1 and 3 form a cycle off the root
  EXPECT_EQ(Vocabulary::FromTree(t).status().code(), StatusCode::kInvalidArgument);
  t = HandTree();
  t.weight.pop_back();
  EXPECT_EQ(Vocabulary::FromTree(t).status().code(), StatusCode::kInvalidArgument);
}

TEST(VocabularyTest, BadTrainingInputIsRejected) {
  VocabularyTrainingOptions o = SmallOptions();
  o.k = 1;
  EXPECT_EQ(TrainVocabulary(TrainingDescriptors(), o).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(TrainVocabulary({}, SmallOptions()).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(TrainVocabulary({cv::Mat(5, 64, CV_32F)}, SmallOptions()).status().code(),
            StatusCode::kInvalidArgument);
}

TEST(VocabularyTest, TrainsFromImages) {
  std::vector<cv::Mat> images = {TexturedImage(1), TexturedImage(2), TexturedImage(3)};
  StatusOr<VocabularyTrainingResult> r = TrainVocabularyFromImages(images, {}, SmallOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->num_images, 3);
  EXPECT_GT(r->num_descriptors, 1000u);
  images.push_back(cv::Mat());
  EXPECT_EQ(TrainVocabularyFromImages(images, {}, SmallOptions()).status().code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace exomap::core::recognition
