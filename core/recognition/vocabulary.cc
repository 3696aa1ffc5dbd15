#include "core/recognition/vocabulary.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include "core/common/blob_header.h"
#include "core/recognition/byte_io.h"

namespace exomap::core::recognition {
namespace {

// Version 2: a blob header ("EXVC"), then k, L, weighting, scoring, the counts and the
// arrays. Version 1 (earlier releases): "EXOVOCAB", version 1, the same body and a CRC-32
// trailer over all of it; still read.
constexpr BlobFormat kVocabularyBlob{"exomap vocabulary", "EXVC", 2};
constexpr std::string_view kVersionOneMagic = "EXOVOCAB";
constexpr uint32_t kVersionOne = 1;
constexpr uint32_t kWeightingTfIdf = 0;  // DBoW2's TF_IDF
constexpr uint32_t kScoringL1 = 0;       // DBoW2's L1_NORM
constexpr uint32_t kMaxNodes = 1u << 27;

template <typename T>
void PutArray(ByteWriter* w, const std::vector<T>& v) {
  w->PutBytes(v.data(), v.size() * sizeof(T));
}

template <typename T>
bool GetArray(ByteReader* r, size_t n, std::vector<T>* v) {
  if (r->remaining() / sizeof(T) < n) return false;
  v->resize(n);
  return r->GetBytes(v->data(), n * sizeof(T));
}

template <typename T>
size_t Bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace

StatusOr<Vocabulary> Vocabulary::FromTree(const VocabularyTree& tree) {
  const size_t n = tree.parent.size();
  if (n < 2 || tree.descriptor.size() != n || tree.word_id.size() != n || tree.weight.size() != n) {
    return InvalidArgument(
        "vocabulary tree needs a root and at least one word, with one "
        "descriptor, word id and weight per node");
  }
  if (n > kMaxNodes) return InvalidArgument("vocabulary tree has too many nodes");
  // Children of each node in order of appearance (a counting sort by parent).
  std::vector<uint32_t> start(n + 1, 0), children(n - 1);
  for (size_t i = 1; i < n; ++i) {
    if (tree.parent[i] >= n || tree.parent[i] == i) {
      return InvalidArgument("vocabulary node " + std::to_string(i) + " has a bad parent");
    }
    ++start[tree.parent[i] + 1];
  }
  for (size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t i = 1; i < n; ++i) children[fill[tree.parent[i]]++] = static_cast<uint32_t>(i);

  Vocabulary v;
  v.k_ = tree.k;
  v.levels_ = tree.levels;
  std::vector<uint32_t> order;  // breadth-first: order[new id] = old id
  order.reserve(n);
  order.push_back(0);
  v.first_child_.assign(n, 0);
  v.num_children_.assign(n, 0);
  v.node_word_.assign(n, -1);
  v.descriptors_.assign(n * kDescriptorWords, 0);
  for (size_t id = 0; id < order.size(); ++id) {
    const uint32_t old = order[id];
    const uint32_t count = start[old + 1] - start[old];
    v.first_child_[id] = count ? static_cast<uint32_t>(order.size()) : 0;
    v.num_children_[id] = count;
    for (uint32_t c = start[old]; c < start[old + 1]; ++c) order.push_back(children[c]);
    std::copy(tree.descriptor[old].begin(), tree.descriptor[old].end(),
              v.descriptors_.begin() + id * kDescriptorWords);
    if (count == 0) v.node_word_[id] = tree.word_id[old];
  }
  if (order.size() != n) {
    return InvalidArgument("vocabulary nodes do not form one tree under the root (" +
                           std::to_string(order.size()) + " of " + std::to_string(n) +
                           " reachable)");
  }
  size_t num_words = 0;
  for (size_t id = 0; id < n; ++id) num_words += v.num_children_[id] == 0 ? 1 : 0;
  v.word_node_.assign(num_words, UINT32_MAX);
  v.word_weight_.assign(num_words, 0.0f);
  for (size_t id = 0; id < n; ++id) {
    if (v.num_children_[id] != 0) continue;
    const int32_t w = v.node_word_[id];
    if (w < 0 || static_cast<size_t>(w) >= num_words || v.word_node_[w] != UINT32_MAX) {
      return InvalidArgument("vocabulary leaves must carry the word ids 0.." +
                             std::to_string(num_words - 1) + " once each");
    }
    v.word_node_[w] = static_cast<uint32_t>(id);
    v.word_weight_[w] = static_cast<float>(std::max(0.0, tree.weight[order[id]]));
  }
  return v;
}

uint32_t Vocabulary::WordOf(const uint64_t* descriptor) const {
  if (empty()) return 0;
  uint32_t node = 0;
  while (num_children_[node] != 0) {
    const uint32_t first = first_child_[node], last = first + num_children_[node];
    uint32_t best = first;
    int best_distance = 257;
    for (uint32_t c = first; c < last; ++c) {
      const int d = HammingDistance(descriptor, &descriptors_[size_t{c} * kDescriptorWords]);
      if (d < best_distance) {
        best_distance = d;
        best = c;
      }
    }
    node = best;
  }
  return static_cast<uint32_t>(node_word_[node]);
}

uint32_t Vocabulary::WordOf(const uint8_t* bytes) const {
  const Descriptor256 d = DescriptorFromBytes(bytes);
  return WordOf(d.data());
}

Descriptor256 Vocabulary::WordDescriptor(uint32_t word) const {
  Descriptor256 d{};
  if (word >= num_words()) return d;
  const auto it = descriptors_.begin() + size_t{word_node_[word]} * kDescriptorWords;
  std::copy(it, it + kDescriptorWords, d.begin());
  return d;
}

StatusOr<BowVector> Vocabulary::Transform(const cv::Mat& descriptors) const {
  if (empty()) return FailedPrecondition("the vocabulary is empty; train or load one first");
  if (descriptors.empty()) return BowVector{};
  if (descriptors.type() != CV_8U || descriptors.cols != kDescriptorBytes) {
    return InvalidArgument("BoW transform needs N x 32 CV_8U (ORB) descriptors");
  }
  BowVector v;
  v.reserve(descriptors.rows);
  for (int i = 0; i < descriptors.rows; ++i) {
    const uint32_t w = WordOf(descriptors.ptr<uint8_t>(i));
    if (word_weight_[w] > 0) v.push_back({w, word_weight_[w]});
  }
  std::sort(v.begin(), v.end(),
            [](const BowEntry& a, const BowEntry& b) { return a.word < b.word; });
  size_t out = 0;  // merge repeated words: TF-IDF sums the word's IDF per occurrence
  for (size_t i = 0; i < v.size(); ++i) {
    if (out > 0 && v[out - 1].word == v[i].word) {
      v[out - 1].weight += v[i].weight;
    } else {
      v[out++] = v[i];
    }
  }
  v.resize(out);
  NormalizeL1(&v);
  return v;
}

Status Vocabulary::SetIdfWeights(const std::vector<cv::Mat>& images_descriptors) {
  if (empty()) return FailedPrecondition("the vocabulary is empty");
  if (images_descriptors.empty()) return InvalidArgument("IDF weights need training images");
  std::vector<uint32_t> images_with_word(num_words(), 0), last_image(num_words(), UINT32_MAX);
  for (size_t img = 0; img < images_descriptors.size(); ++img) {
    const cv::Mat& d = images_descriptors[img];
    if (d.empty()) continue;
    if (d.type() != CV_8U || d.cols != kDescriptorBytes) {
      return InvalidArgument("image " + std::to_string(img) + " has no N x 32 CV_8U descriptors");
    }
    for (int i = 0; i < d.rows; ++i) {
      const uint32_t w = WordOf(d.ptr<uint8_t>(i));
      if (last_image[w] != img) {
        last_image[w] = static_cast<uint32_t>(img);
        ++images_with_word[w];
      }
    }
  }
  const double n = static_cast<double>(images_descriptors.size());
  for (uint32_t w = 0; w < num_words(); ++w) {
    word_weight_[w] =
        images_with_word[w] ? static_cast<float>(std::log(n / images_with_word[w])) : 0.f;
  }
  return Status::Ok();
}

std::string Vocabulary::Serialize() const {
  std::string out;
  out.reserve(64 + num_nodes() * (12 + kDescriptorBytes) + num_words() * 4);
  ByteWriter w(&out);
  w.Put(static_cast<uint32_t>(k_));
  w.Put(static_cast<uint32_t>(levels_));
  w.Put(kWeightingTfIdf);
  w.Put(kScoringL1);
  w.Put(num_nodes());
  w.Put(num_words());
  PutArray(&w, first_child_);
  PutArray(&w, num_children_);
  PutArray(&w, node_word_);
  PutArray(&w, descriptors_);
  PutArray(&w, word_weight_);
  return WrapBlob(kVocabularyBlob, out);
}

namespace {

// The body of a version-1 or version-2 vocabulary blob, checked against its CRC.
StatusOr<std::string_view> VocabularyBody(std::string_view blob) {
  if (blob.substr(0, kVersionOneMagic.size()) != kVersionOneMagic) {
    return UnwrapBlob(kVocabularyBlob, blob);
  }
  std::string_view payload;
  uint32_t version = 0;
  if (!CheckCrcTrailer(blob, &payload) || payload.size() < kVersionOneMagic.size() + 4) {
    return DataLoss("exomap vocabulary: CRC mismatch (version 1)");
  }
  std::memcpy(&version, payload.data() + kVersionOneMagic.size(), sizeof(version));
  if (version != kVersionOne) {
    return DataLoss("exomap vocabulary: unknown version " + std::to_string(version));
  }
  return payload.substr(kVersionOneMagic.size() + 4);
}

}  // namespace

StatusOr<Vocabulary> Vocabulary::Deserialize(std::string_view blob) {
  StatusOr<std::string_view> body = VocabularyBody(blob);
  if (!body.ok()) return body.status();
  ByteReader r(*body);
  uint32_t k = 0, levels = 0, weighting = 0, scoring = 0, nodes = 0, words = 0;
  if (!r.Get(&k) || !r.Get(&levels) || !r.Get(&weighting) || !r.Get(&scoring) || !r.Get(&nodes) ||
      !r.Get(&words) || weighting != kWeightingTfIdf || scoring != kScoringL1 ||
      nodes > kMaxNodes || words >= nodes) {
    return DataLoss("exomap vocabulary header is inconsistent");
  }
  Vocabulary v;
  v.k_ = static_cast<int>(k);
  v.levels_ = static_cast<int>(levels);
  if (!GetArray(&r, nodes, &v.first_child_) || !GetArray(&r, nodes, &v.num_children_) ||
      !GetArray(&r, nodes, &v.node_word_) ||
      !GetArray(&r, size_t{nodes} * kDescriptorWords, &v.descriptors_) ||
      !GetArray(&r, words, &v.word_weight_) || r.remaining() != 0) {
    return DataLoss("exomap vocabulary arrays do not match its header");
  }
  std::string why;
  if (!v.CheckLayoutAndIndexWords(&why))
    return DataLoss("exomap vocabulary is not a valid tree: " + why);
  return v;
}

bool Vocabulary::CheckLayoutAndIndexWords(std::string* why) {
  const uint32_t n = num_nodes();
  std::vector<uint32_t>& word_node = word_node_;
  word_node.assign(word_weight_.size(), UINT32_MAX);
  uint64_t next = 1;  // breadth-first: children of node i start where the previous ended
  for (uint32_t i = 0; i < n; ++i) {
    if (i > 0 && i >= next) {
      *why = "node " + std::to_string(i) + " is unreachable";
      return false;
    }
    if (num_children_[i] == 0) {
      const int32_t w = node_word_[i];
      if (w < 0 || static_cast<size_t>(w) >= word_node.size() || word_node[w] != UINT32_MAX) {
        *why = "leaf " + std::to_string(i) + " has a bad or repeated word id";
        return false;
      }
      word_node[w] = i;
    } else if (first_child_[i] != next || node_word_[i] != -1) {
      *why = "node " + std::to_string(i) + " breaks the breadth-first layout";
      return false;
    }
    next += num_children_[i];
  }
  if (next != n || std::count(word_node.begin(), word_node.end(), UINT32_MAX) != 0) {
    *why = "child ranges or word ids do not cover the arrays";
    return false;
  }
  return true;
}

Status Vocabulary::SaveToFile(const std::string& path) const {
  const std::string blob = Serialize();
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f || !f.write(blob.data(), static_cast<std::streamsize>(blob.size()))) {
    return FailedPrecondition("could not write the vocabulary to " + path);
  }
  return Status::Ok();
}

StatusOr<Vocabulary> Vocabulary::LoadFromFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return NotFound("cannot open vocabulary file " + path);
  f.seekg(0, std::ios::end);
  const std::streamoff size = f.tellg();
  f.seekg(0, std::ios::beg);
  std::string blob(static_cast<size_t>(std::max<std::streamoff>(size, 0)), '\0');
  if (size < 0 || !f.read(blob.data(), size)) {
    return DataLoss("could not read vocabulary file " + path);
  }
  return Deserialize(blob);
}

size_t Vocabulary::MemoryBytes() const {
  return Bytes(first_child_) + Bytes(num_children_) + Bytes(node_word_) + Bytes(descriptors_) +
         Bytes(word_weight_) + Bytes(word_node_);
}

}  // namespace exomap::core::recognition
