#pragma once
// Place labels from a CSV of time ranges: "start,end,label" rows (seconds, inclusive, in the
// same clock as the source's timestamps); an optional first line "start,end,label"; blank
// lines and lines starting with '#' skipped.

#include <string>
#include <vector>

#include "core/common/status.h"

namespace exomap::import {

struct LabelRange {
  double start = 0, end = 0;
  std::string label;
};

// Reads the file; errors name it and the 1-based line (bad number, start > end, a label
// that is not 1-64 characters of [a-z0-9_-]).
core::StatusOr<std::vector<LabelRange>> ReadLabelRanges(const std::string& path);

// The label of the first range containing t, or "".
std::string LabelAt(const std::vector<LabelRange>& ranges, double t);

}  // namespace exomap::import
