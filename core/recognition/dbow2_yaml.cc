#include "core/recognition/dbow2_yaml.h"

#include <zlib.h>

#include <charconv>
#include <unordered_map>
#include <vector>

#include "core/common/stopwatch.h"

namespace exomap::core::recognition {
namespace {

using std::string_view;

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// The value text after "key:" inside a record, up to ',' or '}' ("" when absent).
string_view FieldValue(string_view record, string_view key) {
  size_t pos = 0;
  while ((pos = record.find(key, pos)) != string_view::npos) {
    const bool at_start =
        pos == 0 || record[pos - 1] == '{' || record[pos - 1] == ',' || IsSpace(record[pos - 1]);
    pos += key.size();
    if (at_start && pos < record.size() && record[pos] == ':') break;
  }
  if (pos == string_view::npos) return {};
  size_t begin = pos + 1, end = begin;
  while (begin < record.size() && IsSpace(record[begin])) ++begin;
  if (begin < record.size() && record[begin] == '"') {
    end = record.find('"', begin + 1);
    return end == string_view::npos ? string_view{} : record.substr(begin + 1, end - begin - 1);
  }
  end = begin;
  while (end < record.size() && record[end] != ',' && record[end] != '}' && !IsSpace(record[end])) {
    ++end;
  }
  return record.substr(begin, end - begin);
}

template <typename T>
bool ParseNumber(string_view s, T* out) {
  if (s.empty()) return false;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && p == s.data() + s.size();
}

// A top-level scalar "key: value" of the header (before "nodes:").
bool HeaderInt(string_view header, string_view key, int* out) {
  size_t line = 0;
  while (line < header.size()) {
    size_t end = header.find('\n', line);
    if (end == string_view::npos) end = header.size();
    string_view l = header.substr(line, end - line);
    while (!l.empty() && IsSpace(l.front())) l.remove_prefix(1);
    while (!l.empty() && IsSpace(l.back())) l.remove_suffix(1);
    if (l.size() > key.size() && l.substr(0, key.size()) == key && l[key.size()] == ':') {
      string_view v = l.substr(key.size() + 1);
      while (!v.empty() && IsSpace(v.front())) v.remove_prefix(1);
      return ParseNumber(v, out);
    }
    line = end + 1;
  }
  return false;
}

// Splits a descriptor string into its numbers; false when one is not an integer.
bool DescriptorNumbers(string_view s, std::vector<int>* numbers) {
  numbers->clear();
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && IsSpace(s[i])) ++i;
    size_t j = i;
    while (j < s.size() && !IsSpace(s[j])) ++j;
    if (j > i) {
      int v = 0;
      if (!ParseNumber(s.substr(i, j - i), &v)) return false;
      numbers->push_back(v);
    }
    i = j;
  }
  return true;
}

// Calls fn(record) for each "{ ... }" record in a section.
template <typename Fn>
Status ForEachRecord(string_view section, Fn fn) {
  size_t pos = 0;
  while ((pos = section.find('{', pos)) != string_view::npos) {
    const size_t end = section.find('}', pos);
    if (end == string_view::npos) return InvalidArgument("unterminated record in vocabulary");
    EXOMAP_RETURN_IF_ERROR(fn(section.substr(pos + 1, end - pos - 1)));
    pos = end + 1;
  }
  return Status::Ok();
}

// Layout of one descriptor string: 32 bytes (DBoW2) or "0 32 " + 32 bytes (early DBoW3).
enum class Layout { kUnknown, kDbow2, kEarlyDbow3 };

}  // namespace

StatusOr<Dbow2YamlResult> ParseDbow2YamlVocabulary(string_view text,
                                                   const Dbow2YamlOptions& options) {
  const Stopwatch watch;
  const size_t nodes_pos = text.find("nodes:");
  const size_t words_pos = text.find("words:");
  if (text.find("vocabulary:") == string_view::npos || nodes_pos == string_view::npos ||
      words_pos == string_view::npos || words_pos < nodes_pos) {
    return InvalidArgument(
        "not a DBoW2 vocabulary: expected 'vocabulary:', 'nodes:' and "
        "'words:' sections");
  }
  int k = 0, levels = 0, scoring = -1, weighting = -1;
  const string_view header = text.substr(0, nodes_pos);
  if (!HeaderInt(header, "k", &k) || !HeaderInt(header, "L", &levels) ||
      !HeaderInt(header, "scoringType", &scoring) ||
      !HeaderInt(header, "weightingType", &weighting)) {
    return InvalidArgument("DBoW2 vocabulary header lacks k, L, scoringType or weightingType");
  }
  if (weighting != 0 || scoring != 0) {
    return FailedPrecondition(
        "only TF-IDF weighting with L1 scoring (weightingType 0, "
        "scoringType 0) is supported; the file has weightingType " +
        std::to_string(weighting) + ", scoringType " + std::to_string(scoring));
  }
  Dbow2YamlResult result;
  VocabularyTree tree;
  tree.k = k;
  tree.levels = levels;
  tree.parent.push_back(0);
  tree.descriptor.push_back({});
  tree.word_id.push_back(-1);
  tree.weight.push_back(0);
  std::unordered_map<int64_t, uint32_t> index_of{{0, 0}};  // file node id -> tree index
  std::vector<int64_t> file_parent{0};
  std::vector<int> numbers;
  Layout layout = Layout::kUnknown;
  Status s = ForEachRecord(text.substr(nodes_pos, words_pos - nodes_pos), [&](string_view r) {
    int64_t id = 0, parent = 0;
    double weight = 0;
    if (!ParseNumber(FieldValue(r, "nodeId"), &id) ||
        !ParseNumber(FieldValue(r, "parentId"), &parent) ||
        !ParseNumber(FieldValue(r, "weight"), &weight) ||
        !DescriptorNumbers(FieldValue(r, "descriptor"), &numbers)) {
      return InvalidArgument("malformed vocabulary node record: {" + std::string(r) + "}");
    }
    Layout this_layout = Layout::kUnknown;
    if (numbers.size() == kDescriptorBytes) this_layout = Layout::kDbow2;
    if (numbers.size() == kDescriptorBytes + 2 && numbers[0] == 0 && numbers[1] == 32) {
      this_layout = Layout::kEarlyDbow3;
    }
    if (this_layout == Layout::kUnknown || (layout != Layout::kUnknown && this_layout != layout)) {
      return InvalidArgument("vocabulary node " + std::to_string(id) +
                             " has a descriptor that is neither 32 bytes (DBoW2) nor "
                             "'0 32 ' + 32 bytes (early DBoW3), or mixes the two");
    }
    layout = this_layout;
    const size_t skip = layout == Layout::kEarlyDbow3 ? 2 : 0;
    std::array<uint8_t, kDescriptorBytes> bytes;
    for (int b = 0; b < kDescriptorBytes; ++b) {
      const int v = numbers[skip + b];
      if (v < 0 || v > 255) return InvalidArgument("vocabulary descriptor byte out of range");
      bytes[b] = static_cast<uint8_t>(v);
    }
    if (!index_of.emplace(id, static_cast<uint32_t>(tree.parent.size())).second) {
      return InvalidArgument("vocabulary node id " + std::to_string(id) + " appears twice");
    }
    file_parent.push_back(parent);
    tree.parent.push_back(0);  // resolved below: a parent may come later in the file
    tree.descriptor.push_back(DescriptorFromBytes(bytes.data()));
    tree.word_id.push_back(-1);
    tree.weight.push_back(weight);
    return Status::Ok();
  });
  EXOMAP_RETURN_IF_ERROR(s);
  if (layout == Layout::kEarlyDbow3 && !options.convert_early_dbow3) {
    return FailedPrecondition(
        "vocabulary is in the early DBoW3 layout (descriptors start with "
        "'0 32 '), which DBoW2 misreads; enable conversion or retrain");
  }
  for (size_t i = 1; i < tree.parent.size(); ++i) {
    const auto it = index_of.find(file_parent[i]);
    if (it == index_of.end()) {
      return InvalidArgument("vocabulary node has unknown parent " +
                             std::to_string(file_parent[i]));
    }
    tree.parent[i] = it->second;
  }
  s = ForEachRecord(text.substr(words_pos), [&](string_view r) {
    int64_t word = 0, node = 0;
    if (!ParseNumber(FieldValue(r, "wordId"), &word) ||
        !ParseNumber(FieldValue(r, "nodeId"), &node)) {
      return InvalidArgument("malformed vocabulary word record: {" + std::string(r) + "}");
    }
    const auto it = index_of.find(node);
    if (it == index_of.end() || it->second == 0 || word < 0 || word > INT32_MAX) {
      return InvalidArgument("vocabulary word " + std::to_string(word) + " names a bad node");
    }
    tree.word_id[it->second] = static_cast<int32_t>(word);
    return Status::Ok();
  });
  EXOMAP_RETURN_IF_ERROR(s);
  StatusOr<Vocabulary> voc = Vocabulary::FromTree(tree);
  if (!voc.ok()) return InvalidArgument("DBoW2 vocabulary: " + voc.status().message());
  result.vocabulary = std::move(voc).value();
  result.converted_from_early_dbow3 = layout == Layout::kEarlyDbow3;
  result.num_nodes = tree.parent.size() - 1;
  result.seconds = watch.Seconds();
  return result;
}

StatusOr<Dbow2YamlResult> LoadDbow2YamlVocabulary(const std::string& path,
                                                  const Dbow2YamlOptions& options) {
  const Stopwatch watch;
  gzFile f = gzopen(path.c_str(), "rb");  // also reads uncompressed files
  if (f == nullptr) return NotFound("cannot open vocabulary file " + path);
  std::string text;
  std::vector<char> buffer(1 << 20);
  int n = 0;
  while ((n = gzread(f, buffer.data(), static_cast<unsigned>(buffer.size()))) > 0) {
    text.append(buffer.data(), static_cast<size_t>(n));
  }
  int err = Z_OK;
  const char* message = n < 0 ? gzerror(f, &err) : nullptr;
  const std::string error = message ? message : "";
  gzclose(f);
  if (n < 0) return DataLoss("could not decompress vocabulary file " + path + ": " + error);
  StatusOr<Dbow2YamlResult> result = ParseDbow2YamlVocabulary(text, options);
  if (!result.ok()) {
    return Status(result.status().code(), path + ": " + result.status().message());
  }
  result->seconds = watch.Seconds();
  return result;
}

}  // namespace exomap::core::recognition
