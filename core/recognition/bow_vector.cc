#include "core/recognition/bow_vector.h"

#include <algorithm>
#include <cmath>

#include "core/common/blob_header.h"
#include "core/recognition/byte_io.h"

namespace exomap::core::recognition {
namespace {

// Version 2: a blob header, then the entry count and (word, weight) pairs. Version 1 (earlier
// releases): "EXBW", version 1, the same body and a CRC-32 trailer over all of it; still read.
constexpr BlobFormat kBowBlob{"BoW vector blob", "EXBW", 2};
constexpr uint32_t kTrailerVersion = 1;

double SumOfWeights(const BowVector& v) {
  double s = 0;
  for (const BowEntry& e : v) s += std::fabs(e.weight);
  return s;
}

}  // namespace

void NormalizeL1(BowVector* v) {
  const double sum = SumOfWeights(*v);
  if (!(sum > 0)) {
    v->clear();
    return;
  }
  for (BowEntry& e : *v) e.weight = static_cast<float>(std::fabs(e.weight) / sum);
}

double L1Score(const BowVector& a, const BowVector& b) {
  const double na = SumOfWeights(a), nb = SumOfWeights(b);
  if (!(na > 0) || !(nb > 0)) return 0;
  // For L1-normalised non-negative vectors, 1 - 0.5*|a-b|_1 = sum over words of min(a, b).
  double s = 0;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i].word < b[j].word) {
      ++i;
    } else if (b[j].word < a[i].word) {
      ++j;
    } else {
      s += std::min(std::fabs(a[i].weight) / na, std::fabs(b[j].weight) / nb);
      ++i;
      ++j;
    }
  }
  return std::clamp(s, 0.0, 1.0);
}

std::string SerializeBowVector(const BowVector& v) {
  std::string out;
  out.reserve(4 + v.size() * sizeof(BowEntry));
  ByteWriter w(&out);
  w.Put(static_cast<uint32_t>(v.size()));
  for (const BowEntry& e : v) {
    w.Put(e.word);
    w.Put(e.weight);
  }
  return WrapBlob(kBowBlob, out);
}

StatusOr<BowVector> DeserializeBowVector(std::string_view blob) {
  StatusOr<std::string_view> body =
      BlobBody(kBowBlob, blob, kTrailerVersion, HeaderlessLayout::kCrc32Trailer);
  if (!body.ok()) return body.status();
  ByteReader r(*body);
  uint32_t n = 0;
  if (!r.Get(&n) || r.remaining() != static_cast<size_t>(n) * 8) {
    return DataLoss("BoW vector blob has an inconsistent size");
  }
  BowVector v(n);
  for (uint32_t i = 0; i < n; ++i) {
    r.Get(&v[i].word);
    r.Get(&v[i].weight);
    if ((i > 0 && v[i].word <= v[i - 1].word) || !(v[i].weight > 0)) {
      return DataLoss("BoW vector blob is not sorted by word or has a non-positive weight");
    }
  }
  return v;
}

}  // namespace exomap::core::recognition
