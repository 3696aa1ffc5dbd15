// The stored form of an elevation map: exact round trip, and damage is reported.

#include "core/terrain/elevation_serialization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/common/blob_header.h"

namespace exomap::core::terrain {
namespace {

ElevationMap SampleMap() {
  ElevationMap map;
  map.grid = {Eigen::Vector2d(-3.25, 12.5), 0.05, 41, 17};
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> z(-1.0f, 2.0f);
  std::bernoulli_distribution hole(0.4);
  for (int64_t i = 0; i < map.grid.cell_count(); ++i) {
    const bool unknown = hole(rng) || i < 30;  // leading unknown run
    map.elevation.push_back(unknown ? kUnknown : z(rng));
    map.traversability.push_back(unknown ? kUnknown : std::abs(z(rng)) / 2);
  }
  return map;
}

void ExpectSameLayer(const std::vector<float>& a, const std::vector<float>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i])) EXPECT_TRUE(std::isnan(b[i])) << i;
    else EXPECT_EQ(a[i], b[i]) << i;
  }
}

TEST(ElevationSerializationTest, RoundTripIsExact) {
  const ElevationMap map = SampleMap();
  const auto back = DeserializeElevationMap(SerializeElevationMap(map));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->grid, map.grid);
  ExpectSameLayer(back->elevation, map.elevation);
  ExpectSameLayer(back->traversability, map.traversability);
}

TEST(ElevationSerializationTest, EmptyMapRoundTrips) {
  const auto back = DeserializeElevationMap(SerializeElevationMap(ElevationMap()));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->grid.cell_count(), 0);
}

TEST(ElevationSerializationTest, UnknownCellsCostNoValueBytes) {
  ElevationMap map;
  map.grid = {Eigen::Vector2d(0, 0), 0.05, 1000, 1000};
  map.elevation.assign(map.grid.cell_count(), kUnknown);
  map.traversability.assign(map.grid.cell_count(), kUnknown);
  EXPECT_LT(SerializeElevationMap(map).size(), 100u);
}

TEST(ElevationSerializationTest, DamageIsReported) {
  const std::string bytes = SerializeElevationMap(SampleMap());
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  EXPECT_EQ(DeserializeElevationMap(flipped).status().code(), core::StatusCode::kDataLoss);
  EXPECT_EQ(DeserializeElevationMap(bytes.substr(0, bytes.size() - 9)).status().code(), core::StatusCode::kDataLoss);
  EXPECT_EQ(DeserializeElevationMap("PNG whatever").status().code(), core::StatusCode::kDataLoss);
  const core::Status flipped_status = DeserializeElevationMap(flipped).status();
  EXPECT_NE(flipped_status.message().find("elevation map: CRC mismatch"), std::string::npos)
      << flipped_status.message();
}

// The version-1 bytes earlier releases stored: "EXEL", version 1, origin, resolution, size,
// both layers as runs of (unknown count, known count, known values), then a CRC-32 of all that.
std::string VersionOneBytes(const ElevationMap& map) {
  std::string out = "EXEL";
  auto put = [&out](const auto& v) { out.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  put(uint32_t{1});
  put(map.grid.origin.x());
  put(map.grid.origin.y());
  put(map.grid.resolution);
  put(static_cast<int32_t>(map.grid.width));
  put(static_cast<int32_t>(map.grid.height));
  for (const std::vector<float>* layer : {&map.elevation, &map.traversability}) {
    size_t i = 0;
    while (i < layer->size()) {
      uint32_t unknown = 0, known = 0;
      while (i + unknown < layer->size() && std::isnan((*layer)[i + unknown])) ++unknown;
      while (i + unknown + known < layer->size() && !std::isnan((*layer)[i + unknown + known])) ++known;
      put(unknown);
      put(known);
      for (uint32_t k = 0; k < known; ++k) put((*layer)[i + unknown + k]);
      i += unknown + known;
    }
  }
  put(core::Crc32(out));
  return out;
}

TEST(ElevationSerializationTest, MapStoredByAnEarlierReleaseReadsTheSame) {
  const ElevationMap map = SampleMap();
  const std::string old = VersionOneBytes(map);
  const auto back = DeserializeElevationMap(old);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->grid, map.grid);
  ExpectSameLayer(back->elevation, map.elevation);
  ExpectSameLayer(back->traversability, map.traversability);
  EXPECT_EQ(SerializeElevationMap(*back), SerializeElevationMap(map));
  std::string flipped = old;
  flipped[old.size() / 2] ^= 0x10;
  EXPECT_EQ(DeserializeElevationMap(flipped).status().code(), core::StatusCode::kDataLoss);
}

}  // namespace
}  // namespace exomap::core::terrain
