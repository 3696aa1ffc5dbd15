#pragma once
// The session bundle on disk (docs/formats.md): session.yaml, graph.g2o, labels.csv and
// keyframes/<vertex_id>/{color.png, depth.png, right.png, cloud.ply}.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <set>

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

// Writes a bundle a keyframe at a time, so that a session is never held whole in memory:
// Create(dir), AddKeyframe for each keyframe (its files are written at once), then
// Finish(header) writes session.yaml, graph.g2o, labels.csv and vertex_times.csv. All of it
// goes into the sibling folder DIR.partial, which Finish renames to DIR (an empty DIR is
// replaced): DIR never holds a half-written bundle. A writer destroyed before Finish
// succeeds (an error, an exception) removes DIR.partial; a process killed midway leaves a
// DIR.partial that no reader accepts (session.yaml is written last, in it), and the next
// Create for DIR removes it. The files are the same bytes as WriteBundle's for the same
// session.
class BundleWriter {
 public:
  // Refuses (FailedPrecondition) a DIR that is not an empty folder, and a DIR.partial that a
  // writer did not leave; creates DIR.partial.
  static core::StatusOr<std::unique_ptr<BundleWriter>> Create(const std::filesystem::path& dir);
  ~BundleWriter();
  BundleWriter(const BundleWriter&) = delete;
  BundleWriter& operator=(const BundleWriter&) = delete;

  // Writes keyframes/<vertex_id>/{color,depth,right}.png and cloud.ply. Refuses a vertex id
  // added before and any call after Finish; errors name the file and the bundle.
  core::Status AddKeyframe(const core::Keyframe& keyframe);

  // Writes the header files and renames DIR.partial to DIR. Refuses (naming the vertex) a
  // header without a vertex for each added keyframe or without a keyframe for each vertex,
  // and edges graph.g2o would read back as another kind. On any error nothing is left.
  core::Status Finish(const core::SessionHeader& header);

  int keyframes() const { return static_cast<int>(written_.size()); }
  const std::filesystem::path& partial_dir() const { return partial_; }

 private:
  BundleWriter(std::filesystem::path dir, std::filesystem::path partial)
      : dir_(std::move(dir)), partial_(std::move(partial)) {}
  core::Status WriteHeaderAndRename(const core::SessionHeader& header);
  core::Status InBundle(const core::Status& s) const;  // "DIR.partial/" + the file's error

  std::filesystem::path dir_, partial_;
  std::set<int64_t> written_;
  bool done_ = false;  // Finish was called (it succeeded, or it removed DIR.partial)
};

// Writes a whole session as a bundle into `dir` (a new or empty folder) with a
// BundleWriter: the same guarantees, and deterministic (the same session gives
// byte-identical files).
core::Status WriteBundle(const core::Session& session, const std::filesystem::path& dir);

}  // namespace exomap::client
