#include "core/recognition/dbow2_yaml.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <opencv2/imgcodecs.hpp>

#include "core/recognition/orb_features.h"
#include "tests/core/recognition/recognition_test_util.h"

namespace exomap::core::recognition {
namespace {

using testing::DataDir;

std::string VocabularyPath(const std::string& name) {
  return (DataDir() / "vocabulary" / name).string();
}

std::string Gunzip(const std::string& path) {
  std::string text;
  gzFile f = gzopen(path.c_str(), "rb");
  if (f == nullptr) return text;
  char buf[1 << 16];
  int n = 0;
  while ((n = gzread(f, buf, sizeof(buf))) > 0) text.append(buf, n);
  gzclose(f);
  return text;
}

// The text as DBoW2 reads an early-DBoW3 file: the first 32 numbers of each descriptor
// ("0 32 b0 .. b29"), i.e. every descriptor shifted by two bytes.
std::string AsDbow2Misreads(const std::string& text) {
  std::string out;
  size_t pos = 0, q = 0;
  const std::string key = "descriptor:\"";
  while ((q = text.find(key, pos)) != std::string::npos) {
    const size_t begin = q + key.size(), end = text.find('"', begin);
    std::istringstream in(text.substr(begin, end - begin));
    std::string numbers, tok;
    for (int i = 0; i < 32 && in >> tok; ++i) numbers += tok + " ";
    out += text.substr(pos, begin - pos) + numbers;
    pos = end;
  }
  return out + text.substr(pos);
}

// Mean Hamming distance from ORB descriptors of the TUM images to their assigned words.
double MeanDistanceToWords(const Vocabulary& voc) {
  double sum = 0;
  int n = 0;
  for (int i = 1; i <= 10; ++i) {
    const cv::Mat img = cv::imread(
        (DataDir() / "tum_images" / (std::to_string(i) + ".png")).string(), cv::IMREAD_GRAYSCALE);
    if (img.empty()) continue;
    const cv::Mat d = ExtractOrb(img)->descriptors;
    for (int r = 0; r < d.rows; ++r) {
      const Descriptor256 x = DescriptorFromBytes(d.ptr<uint8_t>(r));
      sum += HammingDistance(x.data(), voc.WordDescriptor(voc.WordOf(x.data())).data());
      ++n;
    }
  }
  return n ? sum / n : 1e9;
}

TEST(Dbow2YamlTest, KimeraVocabularyLoadsAsDbow2WroteIt) {
  const std::string path = VocabularyPath("kimera_small_voc_k9L3.yml.gz");
  if (const auto missing = exomap::testing::MissingData({path}); !missing.empty()) GTEST_SKIP() << missing;
  StatusOr<Dbow2YamlResult> r = LoadDbow2YamlVocabulary(path);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_FALSE(r->converted_from_early_dbow3);
  EXPECT_EQ(r->vocabulary.num_words(), 692u);
  EXPECT_EQ(r->vocabulary.k(), 9);
  EXPECT_EQ(r->vocabulary.levels(), 3);
  EXPECT_EQ(r->vocabulary.num_nodes(), r->num_nodes + 1);
  int weighted = 0;
  for (uint32_t w = 0; w < 692; ++w) weighted += r->vocabulary.WordWeight(w) > 0;
  EXPECT_GT(weighted, 600);
  // Our own format keeps it exactly.
  StatusOr<Vocabulary> back = Vocabulary::Deserialize(r->vocabulary.Serialize());
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->Serialize(), r->vocabulary.Serialize());
  // Real descriptors land near their words (random 256-bit pairs differ by ~128 bits).
  EXPECT_LT(MeanDistanceToWords(r->vocabulary), 80);
}

TEST(Dbow2YamlTest, EarlyDbow3LayoutIsDetectedAndConverted) {
  const std::string path = VocabularyPath("slambook_orb_k10L5_tum10img.yml.gz");
  if (const auto missing = exomap::testing::MissingData({path}); !missing.empty()) GTEST_SKIP() << missing;
  StatusOr<Dbow2YamlResult> r = LoadDbow2YamlVocabulary(path);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->converted_from_early_dbow3);
  EXPECT_EQ(r->vocabulary.k(), 10);
  EXPECT_EQ(r->vocabulary.levels(), 5);
  EXPECT_GT(r->vocabulary.num_words(), 4000u);

  // The conversion is right if the TUM images it was trained on fall close to their
  // words, much closer than with DBoW2's silent misreading.
  StatusOr<Dbow2YamlResult> misread = ParseDbow2YamlVocabulary(AsDbow2Misreads(Gunzip(path)));
  ASSERT_TRUE(misread.ok()) << misread.status().ToString();
  EXPECT_FALSE(misread->converted_from_early_dbow3);
  const double converted = MeanDistanceToWords(r->vocabulary);
  const double shifted = MeanDistanceToWords(misread->vocabulary);
  EXPECT_LT(converted, 60);
  EXPECT_LT(converted, 0.7 * shifted) << converted << " vs misread " << shifted;
}

TEST(Dbow2YamlTest, EarlyDbow3LayoutCanBeRefused) {
  const std::string path = VocabularyPath("slambook_orb_k10L5_tum10img.yml.gz");
  if (const auto missing = exomap::testing::MissingData({path}); !missing.empty()) GTEST_SKIP() << missing;
  Dbow2YamlOptions options;
  options.convert_early_dbow3 = false;
  StatusOr<Dbow2YamlResult> r = LoadDbow2YamlVocabulary(path, options);
  EXPECT_EQ(r.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(r.status().message().find("early DBoW3"), std::string::npos);
}

constexpr char kTinyYaml[] = R"(%YAML:1.0
---
vocabulary:
   k: 2
   L: 1
   scoringType: 0
   weightingType: 0
   nodes:
      - { nodeId:2, parentId:0, weight:1.5,
          descriptor:"255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 255 " }
      - { nodeId:1, parentId:0, weight:0.,
          descriptor:"0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 " }
   words:
      - { wordId:0, nodeId:1 }
      - { wordId:1, nodeId:2 }
)";

TEST(Dbow2YamlTest, ParsesInlineTextAndKeepsWordIdsAndWeights) {
  StatusOr<Dbow2YamlResult> r = ParseDbow2YamlVocabulary(kTinyYaml);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->vocabulary.num_words(), 2u);
  const Descriptor256 ones{~0ull, ~0ull, ~0ull, ~0ull}, zero{};
  EXPECT_EQ(r->vocabulary.WordOf(ones.data()), 1u);
  EXPECT_EQ(r->vocabulary.WordOf(zero.data()), 0u);
  EXPECT_FLOAT_EQ(r->vocabulary.WordWeight(1), 1.5f);
  EXPECT_FLOAT_EQ(r->vocabulary.WordWeight(0), 0.0f);
}

TEST(Dbow2YamlTest, MalformedOrUnsupportedFilesAreRefused) {
  std::string text = kTinyYaml;
  EXPECT_EQ(ParseDbow2YamlVocabulary("k: 3").status().code(), StatusCode::kInvalidArgument);
  std::string weighting = text;
  weighting.replace(weighting.find("weightingType: 0"), 16, "weightingType: 1");
  EXPECT_EQ(ParseDbow2YamlVocabulary(weighting).status().code(), StatusCode::kFailedPrecondition);
  std::string short_descriptor = text;
  short_descriptor.replace(short_descriptor.find("\"0 0 0 "), 7, "\"0 ");
  EXPECT_EQ(ParseDbow2YamlVocabulary(short_descriptor).status().code(),
            StatusCode::kInvalidArgument);
  std::string bad_parent = text;
  bad_parent.replace(bad_parent.find("parentId:0"), 10, "parentId:7");
  EXPECT_EQ(ParseDbow2YamlVocabulary(bad_parent).status().code(), StatusCode::kInvalidArgument);
  std::string missing_word = text.substr(0, text.find("      - { wordId:1"));
  EXPECT_EQ(ParseDbow2YamlVocabulary(missing_word).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(LoadDbow2YamlVocabulary("/nonexistent/voc.yml.gz").status().code(),
            StatusCode::kNotFound);
}

}  // namespace
}  // namespace exomap::core::recognition
