#pragma once
// The session bundle on disk (docs/formats.md): session.yaml, graph.g2o, labels.csv and
// keyframes/<vertex_id>/{color.png, depth.png, right.png, cloud.ply}.

#include <filesystem>

#include "core/common/status.h"
#include "core/session/session.h"

namespace exomap::client {

// Reads the camera of a session.yaml file (a bundle's, or one written for a camera alone);
// errors name the file.
core::StatusOr<core::CameraCalibration> ReadCameraFile(const std::filesystem::path& session_yaml);

// Reads and validates session.yaml, graph.g2o and labels.csv (no keyframe data).
// Errors name the file and, where there is one, the line.
core::StatusOr<core::SessionHeader> ReadBundleHeader(const std::filesystem::path& dir);

// Reads the keyframe of one vertex; errors name the missing or malformed file.
core::StatusOr<core::Keyframe> ReadBundleKeyframe(const std::filesystem::path& dir,
                                                  const core::SessionHeader& header,
                                                  int64_t vertex_id);

// Reads and validates a whole bundle.
core::StatusOr<core::Session> ReadBundle(const std::filesystem::path& dir);

// Writes a session as a bundle into `dir` (created if needed). Deterministic: the same
// session gives byte-identical files.
core::Status WriteBundle(const core::Session& session, const std::filesystem::path& dir);

}  // namespace exomap::client
