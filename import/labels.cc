#include "import/labels.h"

#include <charconv>
#include <fstream>

#include "core/session/session_validation.h"

namespace exomap::import {
namespace {

bool ParseNumber(const std::string& s, double* v) {
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *v);
  return !s.empty() && ec == std::errc() && ptr == s.data() + s.size();
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  size_t pos = 0;
  while (true) {
    const size_t comma = line.find(',', pos);
    fields.push_back(line.substr(pos, comma - pos));
    if (comma == std::string::npos) return fields;
    pos = comma + 1;
  }
}

}  // namespace

core::StatusOr<std::vector<LabelRange>> ReadLabelRanges(const std::string& path) {
  std::ifstream in(path);
  if (!in) return core::NotFound(path + ": cannot open the labels file");
  std::vector<LabelRange> ranges;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#' || (line_no == 1 && line == "start,end,label")) continue;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    const std::vector<std::string> f = Split(line);
    LabelRange r;
    if (f.size() != 3) return core::InvalidArgument(where + "expected 'start,end,label'");
    if (!ParseNumber(f[0], &r.start) || !ParseNumber(f[1], &r.end)) {
      return core::InvalidArgument(where + "start and end must be numbers of seconds");
    }
    if (r.start > r.end) return core::InvalidArgument(where + "start is after end");
    if (f[2].empty() || !core::IsValidPlaceLabel(f[2])) {
      return core::InvalidArgument(where + "label '" + f[2] +
                                   "' must be 1-64 characters of [a-z0-9_-]");
    }
    r.label = f[2];
    ranges.push_back(std::move(r));
  }
  return ranges;
}

std::string LabelAt(const std::vector<LabelRange>& ranges, double t) {
  for (const LabelRange& r : ranges) {
    if (t >= r.start && t <= r.end) return r.label;
  }
  return "";
}

}  // namespace exomap::import
