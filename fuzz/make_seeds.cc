// fuzz_seeds OUT: writes each fuzzer's seed corpus into OUT/<fuzzer>/, made by the project's
// own writers from one synthetic session (seeds.h): nothing is downloaded. Exits non-zero
// when a writer fails or a seed does not read back, so a broken seed is never fuzzed from.

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "api/session_convert.h"
#include "bundle_parts.h"
#include "client/bundle/bundle.h"
#include "core/common/blob_header.h"
#include "core/io/g2o.h"
#include "core/io/pcd.h"
#include "core/io/ply.h"
#include "core/recognition/dbow2_yaml.h"
#include "core/recognition/vocabulary.h"
#include "exomap/v1/session_service.pb.h"
#include "seeds.h"

namespace fs = std::filesystem;
using namespace exomap;

namespace {

int failures = 0;

void Check(bool ok, const std::string& what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_seeds: %s\n", what.c_str());
    ++failures;
  }
}

void Write(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
}

// The first `n` points of a keyframe's cloud (seeds stay small).
std::vector<Eigen::Vector3f> Head(const std::vector<Eigen::Vector3f>& cloud, size_t n) {
  return {cloud.begin(), cloud.begin() + std::min(n, cloud.size())};
}

// A PCD v0.7 header for `n` points of float x y z with DATA `data`.
std::string PcdHeader(size_t n, const char* data) {
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
       "TYPE F F F\nCOUNT 1 1 1\nWIDTH " << n << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
    << n << "\nDATA " << data << "\n";
  return h.str();
}

// A depth-2 binary tree: root, two inner nodes, four words; descriptors all bits of a byte.
core::recognition::VocabularyTree TinyTree() {
  core::recognition::VocabularyTree tree;
  tree.k = 2;
  tree.levels = 2;
  const uint32_t parent[] = {0, 0, 0, 1, 1, 2, 2};
  for (int i = 0; i < 7; ++i) {
    tree.parent.push_back(parent[i]);
    core::recognition::Descriptor256 d;
    d.fill(0x0101010101010101ull * static_cast<uint64_t>(i * 37));
    tree.descriptor.push_back(d);
    tree.word_id.push_back(i >= 3 ? i - 3 : -1);
    tree.weight.push_back(i >= 3 ? 0.5 * i : 0.0);
  }
  return tree;
}

// The same tree in DBoW2's YAML layout (what ParseDbow2YamlVocabulary reads).
std::string TinyDbow2Yaml(const core::recognition::VocabularyTree& tree) {
  std::ostringstream y;
  y << "%YAML:1.0\n---\nvocabulary:\n   k: " << tree.k << "\n   L: " << tree.levels
    << "\n   scoringType: 0\n   weightingType: 0\n   nodes:\n";
  for (size_t i = 1; i < tree.parent.size(); ++i) {
    y << "      - { nodeId:" << i << ", parentId:" << tree.parent[i] << ", weight:" << tree.weight[i]
      << ",\n          descriptor:\"";
    const auto* bytes = reinterpret_cast<const uint8_t*>(tree.descriptor[i].data());
    for (int b = 0; b < 32; ++b) y << int(bytes[b]) << ' ';
    y << "\" }\n";
  }
  y << "   words:\n";
  for (size_t i = 0; i < tree.word_id.size(); ++i) {
    if (tree.word_id[i] >= 0) y << "      - { wordId:" << tree.word_id[i] << ", nodeId:" << i << " }\n";
  }
  return y.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds OUT_DIR\n");
    return 2;
  }
  const fs::path out = argv[1];
  core::Session session = client::MakeSyntheticSession(fuzz::SeedSessionOptions());
  for (core::Keyframe& k : session.keyframes) k.cloud = Head(k.cloud, 40);

  // bundle: the whole session, and its header files alone (keyframes/ missing).
  const fs::path tmp = fs::temp_directory_path() / ("exomap-fuzz-seeds-" + std::to_string(getpid()));
  fs::remove_all(tmp);
  Check(client::WriteBundle(session, tmp / "b").ok(), "WriteBundle failed");
  Check(client::ReadBundle(tmp / "b").ok(), "the seed bundle does not read back");
  const std::string packed = fuzz::PackBundleDir(tmp / "b");
  Write(out / "bundle", "session", packed);
  std::vector<std::pair<std::string, std::string>> header_only;
  for (auto& part : fuzz::SplitBundleParts(packed)) {
    if (part.first.rfind("keyframes/", 0) != 0) header_only.push_back(part);
  }
  Write(out / "bundle", "header_only", fuzz::JoinBundleParts(header_only));
  fs::remove_all(tmp);

  // ply: binary with and without labels (our writer), and an ascii file.
  const auto& cloud = session.keyframes[0].cloud;
  Write(out / "ply", "binary", core::EncodePly(cloud));
  Write(out / "ply", "labels", core::EncodePly(Head(cloud, 8), std::vector<int32_t>(Head(cloud, 8).size(), 3)));
  std::ostringstream ascii_ply;
  ascii_ply << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
               "property float z\nproperty int label\nend_header\n0 0 0 1\n1.5 -2 3e-2 2\n-1 4 5 0\n";
  Write(out / "ply", "ascii", ascii_ply.str());
  Check(core::ParsePly(ascii_ply.str(), "ascii").ok(), "the ascii PLY seed does not parse");

  // pcd: the same points as ascii and binary PCD (the project has no PCD writer).
  std::string pcd_ascii = PcdHeader(cloud.size(), "ascii"), pcd_binary = PcdHeader(cloud.size(), "binary");
  for (const Eigen::Vector3f& p : cloud) {
    pcd_ascii += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
    pcd_binary.append(reinterpret_cast<const char*>(p.data()), 12);
  }
  Write(out / "pcd", "ascii", pcd_ascii);
  Write(out / "pcd", "binary", pcd_binary);
  Check(core::ParsePcd(pcd_ascii, "ascii").ok() && core::ParsePcd(pcd_binary, "binary").ok(),
        "a PCD seed does not parse");

  // g2o: the session's graph, with a FIX line.
  std::ostringstream g2o;
  core::WriteG2o(g2o, session.header.vertices, session.header.edges);
  Write(out / "g2o", "graph", g2o.str() + "FIX 0\n");

  // vocabulary: a tiny tree in our blob format, and in DBoW2's YAML.
  const auto tree = TinyTree();
  auto voc = core::recognition::Vocabulary::FromTree(tree);
  Check(voc.ok(), "the seed vocabulary tree is refused: " + voc.status().ToString());
  if (voc.ok()) {  // the body without its blob header: fuzz_vocabulary wraps it again
    const std::string blob = voc->Serialize();
    Write(out / "vocabulary", "tiny", blob.substr(core::kBlobHeaderBytes));
  }
  const std::string yaml = TinyDbow2Yaml(tree);
  Check(core::recognition::ParseDbow2YamlVocabulary(yaml).ok(), "the DBoW2 YAML seed does not parse");
  Write(out / "dbow2_yaml", "tiny", yaml);

  // upload_request: the stream's header message and a keyframe message.
  v1::UploadSessionRequest header;
  api::ToProto(session.header, header.mutable_header());
  Write(out / "upload_request", "header", header.SerializeAsString());
  v1::UploadSessionRequest keyframe;
  api::ToProto(session.keyframes[0], keyframe.mutable_keyframe());
  Write(out / "upload_request", "keyframe", keyframe.SerializeAsString());
  return failures == 0 ? 0 : 1;
}
