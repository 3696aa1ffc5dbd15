#pragma once
// A hierarchical bag-of-words vocabulary over ORB descriptors, as DBoW2 defines it: a
// tree whose leaves are the words, TF-IDF weights, L1-normalised vectors. Held as flat
// arrays in breadth-first order so that it loads from our own blob format at memcpy speed.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/status.h"
#include "core/recognition/binary_descriptor.h"
#include "core/recognition/bow_vector.h"

namespace exomap::core::recognition {

// A vocabulary tree given node by node in any order: what the trainer and the DBoW2
// YAML loader produce. Node 0 is the root; siblings keep their order of appearance.
struct VocabularyTree {
  int k = 0;                              // branching factor it was built with
  int levels = 0;                         // depth L it was built with
  std::vector<uint32_t> parent;           // parent[i] of node i (ignored for the root)
  std::vector<Descriptor256> descriptor;  // cluster centre of each node (root: unused)
  std::vector<int32_t> word_id;           // word of a leaf, -1 for inner nodes
  std::vector<double> weight;             // IDF weight of a leaf (0 = stop word)
};

class Vocabulary {
 public:
  // An empty vocabulary (no words); Transform on it fails.
  Vocabulary() = default;

  // Builds from a tree; InvalidArgument when it is not a tree with words 0..W-1 on its leaves.
  static StatusOr<Vocabulary> FromTree(const VocabularyTree& tree);

  // Branching factor and depth the tree was built with (as recorded, e.g. from DBoW2).
  int k() const { return k_; }
  int levels() const { return levels_; }
  // Words (leaves) and nodes (root included) of the tree; empty() means no words.
  uint32_t num_words() const { return static_cast<uint32_t>(word_node_.size()); }
  uint32_t num_nodes() const { return static_cast<uint32_t>(first_child_.size()); }
  bool empty() const { return word_node_.empty(); }

  // The word reached by descending to the nearest child (Hamming, first on ties), as DBoW2;
  // 0 for an empty vocabulary.
  uint32_t WordOf(const uint64_t* descriptor) const;
  // Same as WordOf for 32 raw descriptor bytes.
  uint32_t WordOf(const uint8_t* bytes) const;
  // IDF weight of a word (0 for words seen in every or no training image, or out of range).
  float WordWeight(uint32_t word) const {
    return word < word_weight_.size() ? word_weight_[word] : 0.0f;
  }
  // The cluster centre of a word's leaf (all zero for a word out of range).
  Descriptor256 WordDescriptor(uint32_t word) const;

  // L1-normalised TF-IDF BoW vector of N x 32 CV_8U descriptors; zero-weight words are
  // dropped; no descriptors give an empty vector.
  StatusOr<BowVector> Transform(const cv::Mat& descriptors) const;

  // Replaces the word weights by idf = ln(N / n_w) over N images' descriptors (n_w images
  // contain word w); a word in no image gets 0, as in DBoW2.
  Status SetIdfWeights(const std::vector<cv::Mat>& images_descriptors);

  // Serialises to the exomap vocabulary format: the common blob header ("EXVC", version 2,
  // CRC-32), then k, L and the arrays.
  std::string Serialize() const;
  // Parses Serialize's output, or an earlier release's version 1 ("EXOVOCAB"); DataLoss when
  // truncated, corrupt or not a valid tree.
  static StatusOr<Vocabulary> Deserialize(std::string_view blob);
  // Writes Serialize() to a file.
  Status SaveToFile(const std::string& path) const;
  // Reads a file written by SaveToFile.
  static StatusOr<Vocabulary> LoadFromFile(const std::string& path);

  // Heap bytes held by the arrays (from their capacities).
  size_t MemoryBytes() const;

 private:
  // Checks the breadth-first layout invariants and fills word_node_; false with a
  // message for the first violation.
  bool CheckLayoutAndIndexWords(std::string* why);

  int k_ = 0;
  int levels_ = 0;
  std::vector<uint32_t> first_child_;   // per node, breadth-first order; node 0 = root
  std::vector<uint32_t> num_children_;  // per node; 0 for leaves
  std::vector<int32_t> node_word_;      // per node; -1 for inner nodes
  std::vector<uint64_t> descriptors_;   // per node, 4 words each, contiguous
  std::vector<float> word_weight_;      // per word
  std::vector<uint32_t> word_node_;     // per word: its leaf
};

}  // namespace exomap::core::recognition
