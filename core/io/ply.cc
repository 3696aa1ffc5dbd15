#include "core/io/ply.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace exomap::core {
namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // only for lists
};

struct PlyElement {
  std::string name;
  int64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kBinaryLittleEndian };

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  size_t data_offset = 0;  // first byte after "end_header\n"
  int lines = 0;           // number of header lines
};

bool ParseType(const std::string& s, PlyType* type) {
  static const std::pair<const char*, PlyType> kNames[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [name, t] : kNames) {
    if (s == name) {
      *type = t;
      return true;
    }
  }
  return false;
}

size_t TypeSize(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

bool IsFloatType(PlyType t) { return t == PlyType::kFloat32 || t == PlyType::kFloat64; }

Status HeaderError(const std::string& source, int line, const std::string& what) {
  return InvalidArgument(source + ":" + std::to_string(line) + ": " + what);
}

// Reads one header line ending at '\n' (a trailing '\r' is dropped); false at end of bytes.
bool NextLine(const std::string& bytes, size_t* pos, std::string* line) {
  if (*pos >= bytes.size()) return false;
  size_t end = bytes.find('\n', *pos);
  if (end == std::string::npos) return false;
  *line = bytes.substr(*pos, end - *pos);
  if (!line->empty() && line->back() == '\r') line->pop_back();
  *pos = end + 1;
  return true;
}

Status ParseElementLine(std::istringstream& words, const std::string& source, int line,
                        PlyHeader* header) {
  PlyElement element;
  std::string count;
  if (!(words >> element.name >> count)) {
    return HeaderError(source, line, "malformed element line");
  }
  char* end = nullptr;
  errno = 0;
  long long n = std::strtoll(count.c_str(), &end, 10);
  if (*end != '\0' || errno != 0 || n < 0) {
    return HeaderError(source, line,
                       "element '" + element.name + "' has a bad count '" + count + "'");
  }
  element.count = n;
  header->elements.push_back(std::move(element));
  return Status::Ok();
}

Status ParsePropertyLine(std::istringstream& words, const std::string& source, int line,
                         PlyHeader* header) {
  if (header->elements.empty()) return HeaderError(source, line, "property before any element");
  PlyProperty prop;
  std::string type;
  if (!(words >> type)) return HeaderError(source, line, "malformed property line");
  if (type == "list") {
    std::string count_type, item_type;
    if (!(words >> count_type >> item_type >> prop.name) ||
        !ParseType(count_type, &prop.count_type) || !ParseType(item_type, &prop.type) ||
        IsFloatType(prop.count_type)) {
      return HeaderError(source, line, "malformed list property");
    }
    prop.is_list = true;
  } else {
    if (!ParseType(type, &prop.type)) {
      return HeaderError(source, line, "unknown property type '" + type + "'");
    }
    if (!(words >> prop.name)) return HeaderError(source, line, "property without a name");
  }
  header->elements.back().properties.push_back(prop);
  return Status::Ok();
}

StatusOr<PlyHeader> ParseHeader(const std::string& bytes, const std::string& source) {
  PlyHeader header;
  size_t pos = 0;
  std::string line;
  if (!NextLine(bytes, &pos, &line) || line != "ply") {
    return InvalidArgument(source + ": not a PLY file (the first line is not 'ply')");
  }
  int line_no = 1;
  bool have_format = false;
  while (true) {
    if (!NextLine(bytes, &pos, &line)) {
      return InvalidArgument(source + ": truncated header (no end_header line)");
    }
    ++line_no;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "end_header") break;
    if (key == "format") {
      std::string format, version;
      words >> format >> version;
      if (format == "ascii") {
        header.format = PlyFormat::kAscii;
      } else if (format == "binary_little_endian") {
        header.format = PlyFormat::kBinaryLittleEndian;
      } else {
        return HeaderError(
            source, line_no,
            "unsupported format '" + format + "' (supported: ascii, binary_little_endian)");
      }
      have_format = true;
    } else if (key == "element") {
      EXOMAP_RETURN_IF_ERROR(ParseElementLine(words, source, line_no, &header));
    } else if (key == "property") {
      EXOMAP_RETURN_IF_ERROR(ParsePropertyLine(words, source, line_no, &header));
    } else {
      return HeaderError(source, line_no, "unknown header keyword '" + key + "'");
    }
  }
  if (!have_format) return InvalidArgument(source + ": header has no format line");
  header.data_offset = pos;
  header.lines = line_no;
  return header;
}

// Where x, y, z and label sit among the vertex element's properties.
struct VertexLayout {
  int x = -1, y = -1, z = -1, label = -1;
  // Where property k goes in values[4] = {x, y, z, label}; -1 when it is not kept.
  int Slot(size_t k) const {
    const int i = static_cast<int>(k);
    return i == x ? 0 : i == y ? 1 : i == z ? 2 : i == label ? 3 : -1;
  }
};

StatusOr<VertexLayout> FindVertexLayout(const PlyElement& vertex, const std::string& source) {
  VertexLayout layout;
  for (size_t i = 0; i < vertex.properties.size(); ++i) {
    const PlyProperty& p = vertex.properties[i];
    int* slot = p.name == "x"       ? &layout.x
                : p.name == "y"     ? &layout.y
                : p.name == "z"     ? &layout.z
                : p.name == "label" ? &layout.label
                                    : nullptr;
    if (slot == nullptr) continue;
    if (p.is_list) return InvalidArgument(source + ": vertex property '" + p.name + "' is a list");
    bool want_float = p.name != "label";
    if (want_float != IsFloatType(p.type)) {
      return InvalidArgument(source + ": vertex property '" + p.name + "' must be " +
                             (want_float ? "float or double" : "an integer type"));
    }
    *slot = static_cast<int>(i);
  }
  if (layout.x < 0 || layout.y < 0 || layout.z < 0) {
    return InvalidArgument(source + ": vertex element lacks one of the properties x, y, z");
  }
  return layout;
}

// Decodes one little-endian value of type t at p as a double.
double ReadBinary(const char* p, PlyType t) {
  auto load = [p](auto v) {
    std::memcpy(&v, p, sizeof(v));
    if constexpr (std::endian::native == std::endian::big && sizeof(v) > 1) {
      char* b = reinterpret_cast<char*>(&v);
      for (size_t i = 0; i < sizeof(v) / 2; ++i) std::swap(b[i], b[sizeof(v) - 1 - i]);
    }
    return static_cast<double>(v);
  };
  switch (t) {
    case PlyType::kInt8:
      return load(int8_t{});
    case PlyType::kUint8:
      return load(uint8_t{});
    case PlyType::kInt16:
      return load(int16_t{});
    case PlyType::kUint16:
      return load(uint16_t{});
    case PlyType::kInt32:
      return load(int32_t{});
    case PlyType::kUint32:
      return load(uint32_t{});
    case PlyType::kFloat32:
      return load(float{});
    case PlyType::kFloat64:
      return load(double{});
  }
  return 0;
}

bool FitsInt32(double v) {
  return v >= std::numeric_limits<int32_t>::min() && v <= std::numeric_limits<int32_t>::max();
}

Status LabelRangeError(const std::string& source, int64_t index) {
  return InvalidArgument(source + ": the label of vertex " + std::to_string(index) +
                         " does not fit in a 32-bit signed integer");
}

Status TruncatedError(const std::string& source, const std::string& element, int64_t index) {
  return InvalidArgument(source + ": truncated: the data ends inside " + element + " " +
                         std::to_string(index));
}

// The fewest bytes one entry of `element` can take: in binary its fixed-size values and the
// length of each list (a list may be empty); in ascii a non-blank character and a line end.
size_t MinEntryBytes(const PlyElement& element, PlyFormat format) {
  if (format == PlyFormat::kAscii) return 2;
  size_t bytes = 0;
  for (const PlyProperty& p : element.properties) {
    bytes += TypeSize(p.is_list ? p.count_type : p.type);
  }
  return bytes;
}

// InvalidArgument naming the file, the declared count and the file size unless the bytes
// from `pos` on can hold element.count entries; checked before anything is reserved for
// them, so that a header declaring 10^13 vertices is an error rather than an allocation.
Status CheckCountFitsFile(const std::string& bytes, size_t pos, const PlyElement& element,
                          PlyFormat format, const std::string& source) {
  const size_t each = std::max<size_t>(MinEntryBytes(element, format), 1);
  const size_t remain = pos < bytes.size() ? bytes.size() - pos : 0;
  // The last ascii line may end without its line end.
  const size_t room = remain + (format == PlyFormat::kAscii ? 1 : 0);
  if (static_cast<uint64_t>(element.count) <= room / each) return Status::Ok();
  return InvalidArgument(source + ": truncated: the header declares " +
                         std::to_string(element.count) + " " + element.name +
                         " entries of at least " + std::to_string(each) +
                         " bytes each, but the file has " + std::to_string(bytes.size()) +
                         " bytes and " + std::to_string(remain) +
                         " remain for them");
}

// Reads (or, when out is null, skips) one binary element; advances *pos.
Status ReadBinaryElement(const std::string& bytes, const PlyElement& element,
                         const VertexLayout* layout, const std::string& source, size_t* pos,
                         LabeledCloud* out) {
  EXOMAP_RETURN_IF_ERROR(
      CheckCountFitsFile(bytes, *pos, element, PlyFormat::kBinaryLittleEndian, source));
  if (out != nullptr) {
    out->points.reserve(element.count);
    if (layout->label >= 0) out->labels.reserve(element.count);
  }
  double values[4] = {0, 0, 0, 0};
  for (int64_t i = 0; i < element.count; ++i) {
    for (size_t k = 0; k < element.properties.size(); ++k) {
      const PlyProperty& p = element.properties[k];
      size_t n = 1;
      if (p.is_list) {
        if (bytes.size() - *pos < TypeSize(p.count_type)) {
          return TruncatedError(source, element.name, i);
        }
        double c = ReadBinary(bytes.data() + *pos, p.count_type);
        *pos += TypeSize(p.count_type);
        if (c < 0) return InvalidArgument(source + ": negative list length in " + element.name);
        n = static_cast<size_t>(c);
      }
      if ((bytes.size() - *pos) / TypeSize(p.type) < n) {
        return TruncatedError(source, element.name, i);
      }
      if (out != nullptr && !p.is_list) {
        int idx = layout->Slot(k);
        if (idx >= 0) values[idx] = ReadBinary(bytes.data() + *pos, p.type);
      }
      *pos += n * TypeSize(p.type);
    }
    if (out != nullptr) {
      out->points.emplace_back(float(values[0]), float(values[1]), float(values[2]));
      if (layout->label >= 0) {
        if (!FitsInt32(values[3])) return LabelRangeError(source, i);
        out->labels.push_back(static_cast<int32_t>(values[3]));
      }
    }
  }
  return Status::Ok();
}

// Parses one ascii number; integers must be integral and fit in int32 when `integral`.
bool ParseAsciiNumber(const std::string& token, bool integral, double* value) {
  char* end = nullptr;
  if (integral) {
    errno = 0;
    long long v = std::strtoll(token.c_str(), &end, 10);
    if (*end != '\0' || errno != 0 || v < std::numeric_limits<int32_t>::min() ||
        v > std::numeric_limits<uint32_t>::max()) {
      return false;
    }
    *value = static_cast<double>(v);
    return true;
  }
  *value = std::strtod(token.c_str(), &end);
  return !token.empty() && *end == '\0';
}

// Reads (or skips) one ascii element, one entry per line; advances *pos and *line_no.
Status ReadAsciiElement(const std::string& bytes, const PlyElement& element,
                        const VertexLayout* layout, const std::string& source, size_t* pos,
                        int* line_no, LabeledCloud* out) {
  EXOMAP_RETURN_IF_ERROR(CheckCountFitsFile(bytes, *pos, element, PlyFormat::kAscii, source));
  std::string line;
  for (int64_t i = 0; i < element.count; ++i) {
    do {
      size_t end = bytes.find('\n', *pos);
      if (*pos >= bytes.size()) return TruncatedError(source, element.name, i);
      if (end == std::string::npos) end = bytes.size();
      line = bytes.substr(*pos, end - *pos);
      *pos = end + 1;
      ++*line_no;
    } while (line.find_first_not_of(" \t\r") == std::string::npos);
    if (out == nullptr) continue;
    std::istringstream words(line);
    double values[4] = {0, 0, 0, 0};
    for (size_t k = 0; k < element.properties.size(); ++k) {
      const PlyProperty& p = element.properties[k];
      std::string token;
      double v = 0;
      size_t n = 1;
      if (p.is_list) {
        if (!(words >> token) || !ParseAsciiNumber(token, true, &v) || v < 0) {
          return HeaderError(source, *line_no, "bad list length for '" + p.name + "'");
        }
        n = static_cast<size_t>(v);
      }
      for (size_t j = 0; j < n; ++j) {
        if (!(words >> token)) {
          return HeaderError(source, *line_no, "too few values (missing '" + p.name + "')");
        }
        if (!ParseAsciiNumber(token, !IsFloatType(p.type), &v)) {
          return HeaderError(source, *line_no, "bad value '" + token + "' for '" + p.name + "'");
        }
      }
      int idx = layout->Slot(k);
      if (idx >= 0) values[idx] = v;
    }
    out->points.emplace_back(float(values[0]), float(values[1]), float(values[2]));
    if (layout->label >= 0) {
      if (!FitsInt32(values[3])) return LabelRangeError(source, i);
      out->labels.push_back(static_cast<int32_t>(values[3]));
    }
  }
  return Status::Ok();
}

void AppendLittleEndian(std::string* out, const void* value, size_t size) {
  const char* b = static_cast<const char*>(value);
  if constexpr (std::endian::native == std::endian::little) {
    out->append(b, size);
  } else {
    for (size_t i = 0; i < size; ++i) out->push_back(b[size - 1 - i]);
  }
}

}  // namespace

StatusOr<LabeledCloud> ParsePly(const std::string& bytes, const std::string& source_name) {
  StatusOr<PlyHeader> header = ParseHeader(bytes, source_name);
  if (!header.ok()) return header.status();
  const PlyElement* vertex = nullptr;
  for (const PlyElement& e : header->elements) {
    if (e.name == "vertex") vertex = &e;
  }
  if (vertex == nullptr) return InvalidArgument(source_name + ": no vertex element");
  StatusOr<VertexLayout> layout = FindVertexLayout(*vertex, source_name);
  if (!layout.ok()) return layout.status();

  LabeledCloud cloud;
  size_t pos = header->data_offset;
  int line_no = header->lines;
  for (const PlyElement& e : header->elements) {
    LabeledCloud* out = &e == vertex ? &cloud : nullptr;
    Status s = header->format == PlyFormat::kAscii
                   ? ReadAsciiElement(bytes, e, &*layout, source_name, &pos, &line_no, out)
                   : ReadBinaryElement(bytes, e, &*layout, source_name, &pos, out);
    if (!s.ok()) return s;
    if (out != nullptr) break;  // nothing after the vertices is needed
  }
  return cloud;
}

StatusOr<LabeledCloud> ReadPly(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound(path.string() + ": cannot open");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return InvalidArgument(path.string() + ": read error");
  return ParsePly(bytes.str(), path.string());
}

std::string EncodePly(const std::vector<Eigen::Vector3f>& points,
                      const std::vector<int32_t>& labels) {
  const bool with_labels = !labels.empty();
  std::string out = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                    std::to_string(points.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\n";
  if (with_labels) out += "property int label\n";
  out += "end_header\n";
  out.reserve(out.size() + points.size() * (with_labels ? 16 : 12));
  for (size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) AppendLittleEndian(&out, &points[i][k], sizeof(float));
    if (with_labels) AppendLittleEndian(&out, &labels[i], sizeof(int32_t));
  }
  return out;
}

Status WritePly(const std::filesystem::path& path, const std::vector<Eigen::Vector3f>& points,
                const std::vector<int32_t>& labels) {
  if (!labels.empty() && labels.size() != points.size()) {
    return InvalidArgument(path.string() + ": " + std::to_string(labels.size()) + " labels for " +
                           std::to_string(points.size()) + " points");
  }
  std::string bytes = EncodePly(points, labels);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return InvalidArgument(path.string() + ": cannot open for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return InvalidArgument(path.string() + ": write failed");
  return Status::Ok();
}

}  // namespace exomap::core
