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

// Reads and validates session.yaml, graph.g2o and labels.csv (no keyframe data; keyframes/
// may be absent). Errors name the file and, where there is one, the line. No file it reads
// may be a symbolic link.
core::StatusOr<core::SessionHeader> ReadBundleHeader(const std::filesystem::path& dir);

// Opens a bundle whose keyframes are to be read one at a time: ReadBundleHeader, then the
// layout of keyframes/: it is there, every entry of it is the folder of a vertex of
// graph.g2o, and neither it nor an entry is a symbolic link. ReadBundle (and so `exomap
// bundle validate`) and ExomapClient::UploadBundle both open a bundle with it and then read
// every keyframe with ReadBundleKeyframe, so they refuse exactly the same bundles.
core::StatusOr<core::SessionHeader> OpenBundle(const std::filesystem::path& dir);

// Reads the keyframe of one vertex; errors name the missing or malformed file, or the
// symbolic link found in its place.
core::StatusOr<core::Keyframe> ReadBundleKeyframe(const std::filesystem::path& dir,
                                                  const core::SessionHeader& header,
                                                  int64_t vertex_id);

// Reads and validates a whole bundle: OpenBundle, then every keyframe.
core::StatusOr<core::Session> ReadBundle(const std::filesystem::path& dir);

// Writes a session as a bundle into `dir` (created if needed). Deterministic: the same
// session gives byte-identical files.
core::Status WriteBundle(const core::Session& session, const std::filesystem::path& dir);

}  // namespace exomap::client
