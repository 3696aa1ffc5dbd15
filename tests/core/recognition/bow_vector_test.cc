#include "core/recognition/bow_vector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/common/blob_header.h"

namespace exomap::core::recognition {
namespace {

// 1 - 0.5 * | a/|a| - b/|b| |_1 computed densely, the definition DBoW2 uses.
double DenseL1Score(const BowVector& a, const BowVector& b) {
  double na = 0, nb = 0;
  for (const auto& e : a) na += e.weight;
  for (const auto& e : b) nb += e.weight;
  std::map<uint32_t, double> diff;
  for (const auto& e : a) diff[e.word] += e.weight / na;
  for (const auto& e : b) diff[e.word] -= e.weight / nb;
  double l1 = 0;
  for (const auto& [w, d] : diff) l1 += std::fabs(d);
  return 1 - 0.5 * l1;
}

TEST(BowVectorTest, L1ScoreMatchesDbow2Definition) {
  const BowVector a = {{1, 0.5f}, {4, 0.25f}, {9, 0.25f}};
  const BowVector b = {{1, 2.0f}, {5, 1.0f}, {9, 1.0f}};  // not normalised
  EXPECT_NEAR(L1Score(a, b), DenseL1Score(a, b), 1e-6);
  EXPECT_NEAR(L1Score(a, a), 1.0, 1e-6);
  EXPECT_NEAR(L1Score(a, {{2, 1.0f}, {3, 1.0f}}), 0.0, 1e-9);
  EXPECT_EQ(L1Score(a, {}), 0.0);
  EXPECT_NEAR(L1Score(a, b), L1Score(b, a), 1e-9);
}

TEST(BowVectorTest, NormalizeL1SumsToOne) {
  BowVector v = {{0, 3.0f}, {7, 1.0f}};
  NormalizeL1(&v);
  EXPECT_FLOAT_EQ(v[0].weight, 0.75f);
  EXPECT_FLOAT_EQ(v[1].weight, 0.25f);
  BowVector zero = {{0, 0.0f}};
  NormalizeL1(&zero);
  EXPECT_TRUE(zero.empty());
}

TEST(BowVectorTest, BlobRoundTripsAndDetectsCorruption) {
  const BowVector v = {{3, 0.1f}, {70, 0.6f}, {900000, 0.3f}};
  const std::string blob = SerializeBowVector(v);
  StatusOr<BowVector> back = DeserializeBowVector(blob);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, v);
  std::string bad = blob;
  bad[14] ^= 4;
  EXPECT_EQ(DeserializeBowVector(bad).status().code(), StatusCode::kDataLoss);
  EXPECT_EQ(DeserializeBowVector(blob.substr(0, 10)).status().code(), StatusCode::kDataLoss);
  std::string flipped_weight = blob;
  flipped_weight[blob.size() - 1] ^= 0x01;
  const Status status = DeserializeBowVector(flipped_weight).status();
  EXPECT_EQ(status.code(), StatusCode::kDataLoss);
  EXPECT_NE(status.message().find("BoW vector blob: CRC mismatch"), std::string::npos)
      << status.message();
}

// The version-1 bytes earlier releases stored: "EXBW", version 1, the count, (word, weight)
// pairs, then a CRC-32 of all of that.
std::string VersionOneBlob(const BowVector& v) {
  std::string out = "EXBW";
  auto put = [&out](const auto& x) { out.append(reinterpret_cast<const char*>(&x), sizeof(x)); };
  put(uint32_t{1});
  put(static_cast<uint32_t>(v.size()));
  for (const BowEntry& e : v) {
    put(e.word);
    put(e.weight);
  }
  put(Crc32(out));
  return out;
}

TEST(BowVectorTest, BlobStoredByAnEarlierReleaseReadsTheSame) {
  const BowVector v = {{3, 0.1f}, {70, 0.6f}, {900000, 0.3f}};
  const std::string old = VersionOneBlob(v);
  StatusOr<BowVector> back = DeserializeBowVector(old);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(*back, v);
  std::string bad = old;
  bad[14] ^= 4;
  EXPECT_EQ(DeserializeBowVector(bad).status().code(), StatusCode::kDataLoss);
}

}  // namespace
}  // namespace exomap::core::recognition
