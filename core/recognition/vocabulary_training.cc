#include "core/recognition/vocabulary_training.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <random>

#include "core/common/stopwatch.h"

namespace exomap::core::recognition {
namespace {

constexpr size_t kMaxTrainingDescriptors = size_t{1} << 26;

// One k-medians split: the members and centre of each non-empty cluster.
struct Clusters {
  std::vector<Descriptor256> centres;
  std::vector<std::vector<uint32_t>> members;
};

// Builds the tree depth-first over its own copy of the training descriptors.
class TreeBuilder {
 public:
  TreeBuilder(std::vector<uint64_t> data, const VocabularyTrainingOptions& options)
      : data_(std::move(data)), options_(options), rng_(options.seed) {
    tree_.k = options.k;
    tree_.levels = options.levels;
    AddNode(0, Descriptor256{});  // the root
  }

  VocabularyTree Build() {
    std::vector<uint32_t> all(data_.size() / kDescriptorWords);
    for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
    Split(0, all, 0);
    return std::move(tree_);
  }

 private:
  const uint64_t* At(uint32_t i) const { return &data_[size_t{i} * kDescriptorWords]; }

  uint32_t AddNode(uint32_t parent, const Descriptor256& centre) {
    tree_.parent.push_back(parent);
    tree_.descriptor.push_back(centre);
    tree_.word_id.push_back(-1);
    tree_.weight.push_back(0.0);
    return static_cast<uint32_t>(tree_.parent.size() - 1);
  }

  // Clusters the node's members and recurses until depth L or single members.
  void Split(uint32_t node, const std::vector<uint32_t>& members, int level) {
    Clusters clusters = Cluster(members);
    if (clusters.centres.size() == 1 && level > 0) {  // all members identical: a leaf
      tree_.word_id[node] = next_word_++;
      return;
    }
    for (size_t c = 0; c < clusters.centres.size(); ++c) {
      const uint32_t child = AddNode(node, clusters.centres[c]);
      if (level + 1 < options_.levels && clusters.members[c].size() > 1) {
        Split(child, clusters.members[c], level + 1);
      } else {
        tree_.word_id[child] = next_word_++;
      }
      std::vector<uint32_t>().swap(clusters.members[c]);  // free as we go
    }
  }

  double Uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

  // k-means++ seeds: the first uniformly, then with probability proportional to d^2.
  std::vector<Descriptor256> Seed(const std::vector<uint32_t>& m) {
    std::vector<Descriptor256> centres;
    const auto pick = [&](uint32_t i) {
      Descriptor256 c;
      std::copy(At(i), At(i) + kDescriptorWords, c.begin());  // a copy, never an alias
      centres.push_back(c);
    };
    pick(m[rng_() % m.size()]);
    std::vector<double> d2(m.size());
    for (size_t i = 0; i < m.size(); ++i) {
      const double d = HammingDistance(At(m[i]), centres[0].data());
      d2[i] = d * d;
    }
    while (centres.size() < static_cast<size_t>(options_.k)) {
      double total = 0;
      for (double v : d2) total += v;
      if (!(total > 0)) break;  // fewer distinct descriptors than k
      const double target = Uniform() * total;
      size_t chosen = 0;
      for (double acc = 0; chosen + 1 < m.size(); ++chosen) {
        acc += d2[chosen];
        if (acc > target && d2[chosen] > 0) break;
      }
      pick(m[chosen]);
      for (size_t i = 0; i < m.size(); ++i) {
        const double d = HammingDistance(At(m[i]), centres.back().data());
        d2[i] = std::min(d2[i], d * d);
      }
    }
    return centres;
  }

  size_t Nearest(const uint64_t* d, const std::vector<Descriptor256>& centres) const {
    size_t best = 0;
    int best_distance = 257;
    for (size_t c = 0; c < centres.size(); ++c) {
      const int dist = HammingDistance(d, centres[c].data());
      if (dist < best_distance) {
        best_distance = dist;
        best = c;
      }
    }
    return best;
  }

  // Majority-bit centre of each cluster (a bit is set when at least half the members set
  // it, as DBoW2's FORB::meanValue); empty clusters keep their centre.
  void UpdateCentres(const std::vector<uint32_t>& m, const std::vector<uint32_t>& assign,
                     std::vector<Descriptor256>* centres) const {
    std::vector<std::array<uint32_t, 256>> counts(centres->size());
    std::vector<uint32_t> sizes(centres->size(), 0);
    for (auto& c : counts) c.fill(0);
    for (size_t i = 0; i < m.size(); ++i) {
      auto& count = counts[assign[i]];
      ++sizes[assign[i]];
      const uint64_t* d = At(m[i]);
      for (int w = 0; w < kDescriptorWords; ++w) {
        for (uint64_t bits = d[w]; bits != 0; bits &= bits - 1) {
          ++count[w * 64 + std::countr_zero(bits)];
        }
      }
    }
    for (size_t c = 0; c < centres->size(); ++c) {
      if (sizes[c] == 0) continue;
      Descriptor256 centre{};
      for (int b = 0; b < 256; ++b) {
        if (2 * counts[c][b] >= sizes[c]) centre[b / 64] |= uint64_t{1} << (b % 64);
      }
      (*centres)[c] = centre;
    }
  }

  Clusters Cluster(const std::vector<uint32_t>& m) {
    Clusters out;
    if (m.size() <= static_cast<size_t>(options_.k)) {  // each distinct member is a cluster
      for (uint32_t i : m) {
        bool seen = false;
        for (const auto& c : out.centres) seen = seen || HammingDistance(At(i), c.data()) == 0;
        if (seen) continue;
        Descriptor256 c;
        std::copy(At(i), At(i) + kDescriptorWords, c.begin());
        out.centres.push_back(c);
        out.members.push_back({i});
      }
      return out;
    }
    std::vector<Descriptor256> centres = Seed(m);
    std::vector<uint32_t> assign(m.size(), UINT32_MAX);
    for (int it = 0; it < options_.max_iterations; ++it) {
      bool changed = false;
      for (size_t i = 0; i < m.size(); ++i) {
        const uint32_t a = static_cast<uint32_t>(Nearest(At(m[i]), centres));
        changed = changed || a != assign[i];
        assign[i] = a;
      }
      if (!changed) break;
      UpdateCentres(m, assign, &centres);
    }
    std::vector<std::vector<uint32_t>> groups(centres.size());
    for (size_t i = 0; i < m.size(); ++i) groups[assign[i]].push_back(m[i]);
    for (size_t c = 0; c < centres.size(); ++c) {
      if (groups[c].empty()) continue;
      out.centres.push_back(centres[c]);
      out.members.push_back(std::move(groups[c]));
    }
    return out;
  }

  std::vector<uint64_t> data_;
  VocabularyTrainingOptions options_;
  std::mt19937_64 rng_;
  VocabularyTree tree_;
  int32_t next_word_ = 0;
};

}  // namespace

bool VocabularyTrainingOptions::IsValid(std::string* why) const {
  if (k < 2) {
    *why = "vocabulary k must be at least 2";
  } else if (levels < 1) {
    *why = "vocabulary levels must be at least 1";
  } else if (std::pow(static_cast<double>(k), levels) > double{1u << 24}) {
    *why = "vocabulary k^L must be at most 16.7M words";
  } else if (max_iterations < 1) {
    *why = "vocabulary max_iterations must be at least 1";
  } else {
    return true;
  }
  return false;
}

StatusOr<VocabularyTrainingResult> TrainVocabulary(const std::vector<cv::Mat>& images_descriptors,
                                                   const VocabularyTrainingOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) return InvalidArgument(why);
  const Stopwatch watch;
  VocabularyTrainingResult result;
  size_t total = 0;
  for (size_t i = 0; i < images_descriptors.size(); ++i) {
    const cv::Mat& d = images_descriptors[i];
    if (d.empty()) continue;
    if (d.type() != CV_8U || d.cols != kDescriptorBytes) {
      return InvalidArgument("training image " + std::to_string(i) +
                             " has no N x 32 CV_8U (ORB) descriptors");
    }
    total += static_cast<size_t>(d.rows);
    ++result.num_images;
  }
  if (total < 2) return InvalidArgument("vocabulary training needs at least 2 descriptors");
  if (total > kMaxTrainingDescriptors) {
    return ResourceExhausted("vocabulary training is limited to 67M descriptors");
  }
  std::vector<uint64_t> data;  // our own copy: the caller's matrices are never written
  data.reserve(total * kDescriptorWords);
  for (const cv::Mat& d : images_descriptors) {
    for (int r = 0; r < d.rows; ++r) {
      const Descriptor256 x = DescriptorFromBytes(d.ptr<uint8_t>(r));
      data.insert(data.end(), x.begin(), x.end());
    }
  }
  TreeBuilder builder(std::move(data), options);
  StatusOr<Vocabulary> voc = Vocabulary::FromTree(builder.Build());
  if (!voc.ok()) return Internal("trained tree is invalid: " + voc.status().message());
  result.vocabulary = std::move(voc).value();
  EXOMAP_RETURN_IF_ERROR(result.vocabulary.SetIdfWeights(images_descriptors));
  result.num_descriptors = total;
  result.seconds = watch.Seconds();
  return result;
}

StatusOr<VocabularyTrainingResult> TrainVocabularyFromImages(
    const std::vector<cv::Mat>& images, const OrbOptions& orb_options,
    const VocabularyTrainingOptions& options) {
  std::vector<cv::Mat> descriptors;
  descriptors.reserve(images.size());
  for (size_t i = 0; i < images.size(); ++i) {
    StatusOr<OrbFeatures> f = ExtractOrb(images[i], orb_options);
    if (!f.ok()) {
      return Status(f.status().code(),
                    "training image " + std::to_string(i) + ": " + f.status().message());
    }
    descriptors.push_back(f->descriptors);
  }
  return TrainVocabulary(descriptors, options);
}

}  // namespace exomap::core::recognition
