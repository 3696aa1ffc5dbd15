#pragma once
// The byte layout of a keyframe's point-cloud blob (BlobKind::kCloud): what every store
// returns from GetBlob, whatever it does to keep the bytes.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/status.h"

namespace exomap::core {

// Returns a cloud as consecutive little-endian float32 x, y, z (12 bytes a point).
std::string EncodeCloudBlob(const std::vector<Eigen::Vector3f>& cloud);

// Parses bytes made by EncodeCloudBlob; kInvalidArgument when the size is not 12 * n.
StatusOr<std::vector<Eigen::Vector3f>> DecodeCloudBlob(std::string_view bytes);

}  // namespace exomap::core
