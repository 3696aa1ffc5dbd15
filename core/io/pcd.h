#pragma once
// Point clouds in PCD files (PCL's format, v0.7): reads DATA ascii, binary and
// binary_compressed (LZF) with float or double fields x, y, z (other fields skipped).

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace exomap::core {

// Reads a PCD file's x, y, z; errors name the file and what is wrong with it.
StatusOr<std::vector<Eigen::Vector3d>> ReadPcd(const std::filesystem::path& path);

// Parses PCD bytes already in memory; `source_name` is used in error messages.
StatusOr<std::vector<Eigen::Vector3d>> ParsePcd(const std::string& bytes,
                                                const std::string& source_name);

}  // namespace exomap::core
