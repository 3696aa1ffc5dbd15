#include "core/io/pcd.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <fstream>
#include <sstream>

namespace exomap::core {
namespace {

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
  size_t offset = 0;  // bytes from the start of a point (binary) / value index (ascii)
};

struct PcdHeader {
  std::vector<PcdField> fields;
  int64_t points = -1;
  std::string data;
  size_t data_offset = 0;
  size_t point_bytes = 0;
  size_t values_per_point = 0;
};

Status Bad(const std::string& source, const std::string& what) {
  return InvalidArgument(source + ": " + what);
}

// Splits a header line into words.
std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

StatusOr<PcdHeader> ParseHeader(const std::string& bytes, const std::string& source) {
  PcdHeader header;
  size_t pos = 0;
  std::vector<std::string> sizes, types, counts;
  int64_t width = -1, height = 1;
  while (pos < bytes.size() && header.data.empty()) {
    size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) return Bad(source, "header ends before DATA");
    const std::vector<std::string> w = Words(bytes.substr(pos, end - pos));
    pos = end + 1;
    if (w.empty() || w[0][0] == '#') continue;
    const std::vector<std::string> rest(w.begin() + 1, w.end());
    try {
      if (w[0] == "FIELDS") {
        for (const auto& name : rest) header.fields.push_back({name});
      } else if (w[0] == "SIZE") {
        sizes = rest;
      } else if (w[0] == "TYPE") {
        types = rest;
      } else if (w[0] == "COUNT") {
        counts = rest;
      } else if (w[0] == "WIDTH" && !rest.empty()) {
        width = std::stoll(rest[0]);
      } else if (w[0] == "HEIGHT" && !rest.empty()) {
        height = std::stoll(rest[0]);
      } else if (w[0] == "POINTS" && !rest.empty()) {
        header.points = std::stoll(rest[0]);
      } else if (w[0] == "DATA" && !rest.empty()) {
        header.data = rest[0];
      }
    } catch (const std::exception&) {
      return Bad(source, "malformed header line \"" + w[0] + "\"");
    }
  }
  if (header.data.empty()) return Bad(source, "no DATA line");
  header.data_offset = pos;
  if (header.points < 0) {
    if (width < 0 || height < 0) return Bad(source, "no POINTS or WIDTH");
    if (height != 0 && width > std::numeric_limits<int64_t>::max() / height)
      return Bad(source, "WIDTH * HEIGHT is too large");
    header.points = width * height;
  }
  const size_t n = header.fields.size();
  if (sizes.size() != n || types.size() != n || (!counts.empty() && counts.size() != n))
    return Bad(source, "FIELDS, SIZE, TYPE and COUNT disagree in length");
  for (size_t i = 0; i < n; ++i) {
    PcdField& f = header.fields[i];
    try {
      f.size = std::stoi(sizes[i]);
      f.count = counts.empty() ? 1 : std::stoi(counts[i]);
    } catch (const std::exception&) {
      return Bad(source, "malformed SIZE or COUNT");
    }
    f.type = types[i].empty() ? '?' : types[i][0];
    if (f.size <= 0 || f.size > 8 || f.count <= 0) return Bad(source, "bad SIZE or COUNT of " + f.name);
    f.offset = header.data == "ascii" ? header.values_per_point : header.point_bytes;
    header.point_bytes += static_cast<size_t>(f.size) * f.count;
    header.values_per_point += f.count;
  }
  for (const char* axis : {"x", "y", "z"}) {
    bool found = false;
    for (const PcdField& f : header.fields) {
      if (f.name != axis) continue;
      if (f.type != 'F' || (f.size != 4 && f.size != 8))
        return Bad(source, std::string("field ") + axis + " is not float or double");
      found = true;
    }
    if (!found) return Bad(source, std::string("no field ") + axis);
  }
  return header;
}

const PcdField& FieldNamed(const PcdHeader& h, const std::string& name) {
  for (const PcdField& f : h.fields)
    if (f.name == name) return f;
  return h.fields.front();  // not reached: ParseHeader checked x, y, z exist
}

double ReadValue(const char* p, int size) {
  if (size == 4) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  double v;
  std::memcpy(&v, p, 8);
  return v;
}

// The most bytes LZF writes per byte read: a 3-byte back reference copies up to 264 bytes.
constexpr size_t kLzfMaxExpansion = 88;

// LZF decompression (liblzf's format, as PCL writes it); false on malformed input.
bool LzfDecompress(const uint8_t* in, size_t in_len, uint8_t* out, size_t out_len) {
  size_t ip = 0, op = 0;
  while (ip < in_len) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      const size_t run = ctrl + 1;
      if (ip + run > in_len || op + run > out_len) return false;
      std::memcpy(out + op, in + ip, run);
      ip += run;
      op += run;
      continue;
    }
    size_t len = ctrl >> 5;  // a back reference
    if (len == 7) {
      if (ip >= in_len) return false;
      len += in[ip++];
    }
    if (ip >= in_len) return false;
    const size_t back = ((ctrl & 0x1f) << 8) + in[ip++] + 1;
    len += 2;
    if (back > op || op + len > out_len) return false;
    for (size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];
  }
  return op == out_len;
}

// The fewest bytes one point takes in the data after the header: its values in binary, a
// character and a separator per value in ascii.
size_t MinPointBytes(const PcdHeader& h) {
  return h.data == "ascii" ? 2 * h.values_per_point : h.point_bytes;
}

// InvalidArgument naming the file, POINTS and the file size unless the ascii or binary data
// after the header can hold h.points points; checked before anything is allocated for them,
// so that POINTS 10^13 is an error rather than an allocation.
Status CheckPointsFitFile(const std::string& bytes, const PcdHeader& h, const std::string& source) {
  const size_t each = std::max<size_t>(MinPointBytes(h), 1);
  const size_t remain = bytes.size() - h.data_offset;
  // The last ascii value may end without its separator.
  const size_t room = remain + (h.data == "ascii" ? 1 : 0);
  if (static_cast<uint64_t>(h.points) <= room / each) return Status::Ok();
  return Bad(source, "the header declares " + std::to_string(h.points) + " points of at least " +
                         std::to_string(each) + " bytes each, but the file has " +
                         std::to_string(bytes.size()) + " bytes, " + std::to_string(remain) +
                         " of them after the header");
}

StatusOr<std::vector<Eigen::Vector3d>> ParseAscii(const std::string& bytes, const PcdHeader& h,
                                                  const std::string& source) {
  std::istringstream in(bytes.substr(h.data_offset));
  const size_t ix = FieldNamed(h, "x").offset, iy = FieldNamed(h, "y").offset, iz = FieldNamed(h, "z").offset;
  std::vector<Eigen::Vector3d> points;
  // With no points, COUNT is bounded by nothing the file holds: allocate nothing for it.
  if (h.points == 0) return points;
  points.reserve(h.points);
  std::vector<double> values(h.values_per_point);
  for (int64_t i = 0; i < h.points; ++i) {
    for (double& v : values) {
      std::string word;
      if (!(in >> word)) return Bad(source, "ascii data ends at point " + std::to_string(i));
      v = std::strtod(word.c_str(), nullptr);  // "nan" parses too
    }
    points.emplace_back(values[ix], values[iy], values[iz]);
  }
  return points;
}

StatusOr<std::vector<Eigen::Vector3d>> ParseBinary(const std::string& bytes, const PcdHeader& h,
                                                   const std::string& source) {
  const char* data = bytes.data() + h.data_offset;
  const PcdField &fx = FieldNamed(h, "x"), &fy = FieldNamed(h, "y"), &fz = FieldNamed(h, "z");
  std::vector<Eigen::Vector3d> points(h.points);
  for (int64_t i = 0; i < h.points; ++i) {
    const char* p = data + i * h.point_bytes;
    points[i] = {ReadValue(p + fx.offset, fx.size), ReadValue(p + fy.offset, fy.size),
                 ReadValue(p + fz.offset, fz.size)};
  }
  return points;
}

// binary_compressed: uint32 compressed size, uint32 raw size, LZF data; the raw data holds
// each field's values for all points one field after another.
StatusOr<std::vector<Eigen::Vector3d>> ParseCompressed(const std::string& bytes, const PcdHeader& h,
                                                       const std::string& source) {
  uint32_t packed = 0, raw = 0;
  if (bytes.size() - h.data_offset < 8) return Bad(source, "compressed data is truncated");
  std::memcpy(&packed, bytes.data() + h.data_offset, 4);
  std::memcpy(&raw, bytes.data() + h.data_offset + 4, 4);
  if (bytes.size() - h.data_offset - 8 < packed) return Bad(source, "compressed data is truncated");
  if (raw % h.point_bytes != 0 || static_cast<uint64_t>(h.points) != raw / h.point_bytes)
    return Bad(source, "compressed size disagrees with POINTS");
  if (raw / kLzfMaxExpansion > packed)
    return Bad(source, "compressed data of " + std::to_string(packed) + " bytes cannot hold the " +
                           std::to_string(raw) + " bytes of " + std::to_string(h.points) + " points");
  std::vector<uint8_t> data(raw);
  if (!LzfDecompress(reinterpret_cast<const uint8_t*>(bytes.data() + h.data_offset + 8), packed,
                     data.data(), raw))
    return Bad(source, "compressed data is corrupt");
  auto column = [&](const PcdField& f) { return reinterpret_cast<const char*>(data.data()) + f.offset * h.points; };
  const PcdField &fx = FieldNamed(h, "x"), &fy = FieldNamed(h, "y"), &fz = FieldNamed(h, "z");
  std::vector<Eigen::Vector3d> points(h.points);
  for (int64_t i = 0; i < h.points; ++i) {
    points[i] = {ReadValue(column(fx) + i * fx.size * fx.count, fx.size),
                 ReadValue(column(fy) + i * fy.size * fy.count, fy.size),
                 ReadValue(column(fz) + i * fz.size * fz.count, fz.size)};
  }
  return points;
}

}  // namespace

StatusOr<std::vector<Eigen::Vector3d>> ParsePcd(const std::string& bytes, const std::string& source_name) {
  auto header = ParseHeader(bytes, source_name);
  if (!header.ok()) return header.status();
  if (header->data == "ascii" || header->data == "binary") {
    EXOMAP_RETURN_IF_ERROR(CheckPointsFitFile(bytes, *header, source_name));
  }
  if (header->data == "ascii") return ParseAscii(bytes, *header, source_name);
  if (header->data == "binary") return ParseBinary(bytes, *header, source_name);
  if (header->data == "binary_compressed") return ParseCompressed(bytes, *header, source_name);
  return Bad(source_name, "unknown DATA kind \"" + header->data + "\"");
}

StatusOr<std::vector<Eigen::Vector3d>> ReadPcd(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound("cannot open " + path.string());
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return ParsePcd(bytes.str(), path.string());
}

}  // namespace exomap::core
