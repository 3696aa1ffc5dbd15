#pragma once
// A keyframe as the store keeps it (each part checksummed, the cloud compressed), in bytes
// that an upload sets aside until the store writes them: the costly part of storing a
// keyframe is done before the store's write lock is taken.

#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/session/session.h"
#include "storage/blob_rows.h"

namespace exomap::storage {

// Appends the blobs of keyframe `k` (colour, depth, right, cloud; absent parts store none)
// to `blobs` and their stored size to `blob_bytes`. The image blobs point into `k`, which
// must outlive them; the cloud's is compressed and owned.
core::Status EncodeKeyframe(const core::Keyframe& k, std::vector<EncodedBlob>* blobs,
                            int64_t* blob_bytes);

// The blobs of `keyframe` (EncodeKeyframe) in one string.
core::StatusOr<std::string> PrepareKeyframe(const core::Keyframe& keyframe);

// The blobs PrepareKeyframe made, owning their bytes; kDataLoss when `prepared` is not
// what it made (a damaged temporary file).
core::StatusOr<std::vector<EncodedBlob>> ParsePreparedKeyframe(const std::string& prepared);

}  // namespace exomap::storage
