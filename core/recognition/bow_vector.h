#pragma once
// Sparse bag-of-words vectors and DBoW2's L1 similarity score.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/status.h"

namespace exomap::core::recognition {

// One non-zero component of a BoW vector.
struct BowEntry {
  uint32_t word = 0;
  float weight = 0;
  bool operator==(const BowEntry& other) const = default;
};

// A sparse BoW vector: entries sorted by word id, ids unique, weights positive.
using BowVector = std::vector<BowEntry>;

// Scales the weights so that they sum to 1 (an all-zero vector is left empty).
void NormalizeL1(BowVector* v);

// DBoW2's L1 score s = 1 - 0.5 * | v/|v| - w/|w| |_1, in [0, 1]; 1 for equal directions,
// 0 when no word is shared or either vector is empty.
double L1Score(const BowVector& a, const BowVector& b);

// Serialises a BoW vector to a blob behind the common blob header (magic, version, CRC-32).
std::string SerializeBowVector(const BowVector& v);

// Parses a blob of SerializeBowVector (or an earlier release's version 1); DataLoss when
// corrupt or not sorted/unique.
StatusOr<BowVector> DeserializeBowVector(std::string_view blob);

}  // namespace exomap::core::recognition
