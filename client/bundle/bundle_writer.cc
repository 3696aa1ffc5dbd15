// Writing a session bundle (docs/formats.md) a keyframe at a time, into DIR.partial renamed
// to DIR at the end: byte-identical files for the same session.

#include <sstream>
#include <system_error>

#include "client/bundle/bundle.h"
#include "client/bundle/bundle_internal.h"
#include "core/io/g2o.h"
#include "core/io/ply.h"

namespace exomap::client {
namespace {

namespace fs = std::filesystem;
using core::InvalidArgument;
using core::Status;

// In DIR.partial while it is being written (and only then): a DIR.partial holding it was
// left by an interrupted writer and may be removed; any other is the user's.
constexpr char kPartialMarker[] = ".exomap-unfinished-bundle";

// graph.g2o carries no edge kind: the reader calls an edge between consecutive vertex ids
// odometry and any other a loop. Refuse what would come back different.
Status CheckEdgeKinds(const std::vector<core::Edge>& edges) {
  for (const core::Edge& e : edges) {
    const bool consecutive = e.to - e.from == 1 || e.from - e.to == 1;
    const core::EdgeKind read_as = consecutive ? core::EdgeKind::kOdometry : core::EdgeKind::kLoop;
    if (e.kind != read_as) {
      return InvalidArgument("edge " + std::to_string(e.from) + " -> " + std::to_string(e.to) +
                             ": a " + core::EdgeKindName(e.kind) +
                             " edge cannot be written to graph.g2o, which would read it back as " +
                             core::EdgeKindName(read_as) +
                             " (edges between consecutive ids are odometry, others loop)");
    }
  }
  return Status::Ok();
}

// Every vertex has a keyframe and every keyframe a vertex, as the reader requires.
Status CheckKeyframesMatchVertices(const std::vector<core::Vertex>& vertices,
                                   const std::set<int64_t>& written) {
  std::set<int64_t> ids;
  for (const core::Vertex& v : vertices) {
    ids.insert(v.id);
    if (!written.count(v.id)) {
      return InvalidArgument("vertex " + std::to_string(v.id) + ": no keyframe was added for it");
    }
  }
  for (int64_t id : written) {
    if (!ids.count(id)) {
      return InvalidArgument("keyframe " + std::to_string(id) + ": the header has no vertex " +
                             std::to_string(id));
    }
  }
  return Status::Ok();
}

// DIR without a trailing separator, "." or "..", so that DIR.partial is its sibling.
fs::path BundleDir(const fs::path& given) {
  fs::path dir = given.lexically_normal();
  if (!dir.has_filename()) dir = dir.parent_path();
  if (dir.empty() || dir.filename() == "." || dir.filename() == "..") {
    dir = fs::absolute(dir).lexically_normal();
    if (!dir.has_filename()) dir = dir.parent_path();
  }
  return dir;
}

// Ok when DIR is absent or an empty folder.
Status CheckTarget(const fs::path& dir) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (!fs::exists(st)) return Status::Ok();
  if (!fs::is_directory(st)) {
    return core::FailedPrecondition(dir.string() +
                                    ": is not a folder; write a bundle into a new or empty folder");
  }
  if (!fs::is_empty(dir, ec)) {
    return core::FailedPrecondition(dir.string() +
                                    ": is not empty; write a bundle into a new or empty folder");
  }
  return Status::Ok();
}

// Removes a DIR.partial an interrupted writer left; refuses anything else in its place.
Status ClearStalePartial(const fs::path& partial, const fs::path& dir) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(partial, ec);
  if (!fs::exists(st)) return Status::Ok();
  if (!fs::is_directory(st) || !fs::exists(partial / kPartialMarker, ec)) {
    return core::FailedPrecondition(partial.string() + ": is in the way (a bundle is written there " +
                                    "before it is renamed to " + dir.string() +
                                    ") and was not left by exomap; move it away");
  }
  fs::remove_all(partial, ec);
  if (ec) return InvalidArgument(partial.string() + ": cannot remove: " + ec.message());
  return Status::Ok();
}

}  // namespace

core::StatusOr<std::unique_ptr<BundleWriter>> BundleWriter::Create(const fs::path& given) {
  const fs::path dir = BundleDir(given);
  EXOMAP_RETURN_IF_ERROR(CheckTarget(dir));
  fs::path partial = dir;
  partial += ".partial";
  EXOMAP_RETURN_IF_ERROR(ClearStalePartial(partial, dir));
  std::error_code ec;
  fs::create_directories(partial / "keyframes", ec);
  if (ec) return InvalidArgument(partial.string() + ": cannot create: " + ec.message());
  std::unique_ptr<BundleWriter> writer(new BundleWriter(dir, partial));
  EXOMAP_RETURN_IF_ERROR(writer->InBundle(internal::WriteBundleFile(
      partial, kPartialMarker, "an unfinished bundle: exomap removes it when it writes the bundle " +
                                   dir.filename().string() + " again\n")));
  return writer;
}

BundleWriter::~BundleWriter() {
  if (done_) return;
  std::error_code ec;
  fs::remove_all(partial_, ec);
}

Status BundleWriter::InBundle(const Status& s) const {
  if (s.ok()) return s;
  return Status(s.code(), partial_.string() + "/" + s.message());
}

Status BundleWriter::AddKeyframe(const core::Keyframe& k) {
  if (done_) {
    return core::FailedPrecondition(dir_.string() +
                                    ": keyframe added after the bundle was finished or failed");
  }
  if (!written_.insert(k.vertex_id).second) {
    return InvalidArgument("keyframe " + std::to_string(k.vertex_id) + ": added twice");
  }
  const std::string kdir = "keyframes/" + std::to_string(k.vertex_id) + "/";
  Status s = internal::WriteBundleFile(partial_, kdir + "color.png", k.color_png);
  if (s.ok()) s = internal::WriteBundleFile(partial_, kdir + "depth.png", k.depth_png);
  if (s.ok() && !k.right_png.empty()) {
    s = internal::WriteBundleFile(partial_, kdir + "right.png", k.right_png);
  }
  if (s.ok()) s = internal::WriteBundleFile(partial_, kdir + "cloud.ply", core::EncodePly(k.cloud));
  if (s.ok()) return s;
  // A keyframe half on disk cannot be finished: give up the whole bundle now.
  done_ = true;
  std::error_code ec;
  fs::remove_all(partial_, ec);
  return InBundle(s);
}

Status BundleWriter::Finish(const core::SessionHeader& header) {
  if (done_) {
    return core::FailedPrecondition(dir_.string() + ": the bundle was already finished or failed");
  }
  done_ = true;
  Status s = WriteHeaderAndRename(header);
  if (!s.ok()) {
    std::error_code ec;
    fs::remove_all(partial_, ec);
  }
  return s;
}

Status BundleWriter::WriteHeaderAndRename(const core::SessionHeader& header) {
  EXOMAP_RETURN_IF_ERROR(CheckEdgeKinds(header.edges));
  EXOMAP_RETURN_IF_ERROR(CheckKeyframesMatchVertices(header.vertices, written_));
  std::ostringstream graph;
  core::WriteG2o(graph, header.vertices, header.edges);
  // session.yaml last: no reader takes a folder without it for a bundle.
  for (const auto& [name, bytes] :
       {std::pair<std::string, std::string>{"graph.g2o", graph.str()},
        {"labels.csv", internal::EncodeLabelsCsv(header.vertices)},
        {"vertex_times.csv", internal::EncodeVertexTimesCsv(header.vertices)},
        {"session.yaml", internal::EncodeSessionYaml(header)}}) {
    EXOMAP_RETURN_IF_ERROR(InBundle(internal::WriteBundleFile(partial_, name, bytes)));
  }
  std::error_code ec;
  fs::remove(partial_ / kPartialMarker, ec);
  if (ec) return InvalidArgument(partial_.string() + "/" + kPartialMarker + ": " + ec.message());
  EXOMAP_RETURN_IF_ERROR(CheckTarget(dir_));  // nothing appeared in DIR meanwhile
  fs::rename(partial_, dir_, ec);
  if (ec) {
    return InvalidArgument(dir_.string() + ": cannot move " + partial_.string() +
                           " there: " + ec.message());
  }
  return Status::Ok();
}

Status WriteBundle(const core::Session& session, const fs::path& dir) {
  EXOMAP_RETURN_IF_ERROR(CheckEdgeKinds(session.header.edges));  // before any keyframe
  auto writer = BundleWriter::Create(dir);
  if (!writer.ok()) return writer.status();
  for (const core::Keyframe& k : session.keyframes) {
    EXOMAP_RETURN_IF_ERROR((*writer)->AddKeyframe(k));
  }
  return (*writer)->Finish(session.header);
}

}  // namespace exomap::client
