// Reading a session bundle (docs/formats.md). Every error names the file, and the line
// where there is one.

#include <set>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "client/bundle/bundle.h"
#include "client/bundle/bundle_internal.h"
#include "core/io/g2o.h"
#include "core/io/ply.h"
#include "core/session/session_validation.h"

namespace exomap::client {
namespace {

using core::InvalidArgument;
using core::Status;
using core::StatusOr;

// Returns the status with `prefix` put before its message, code unchanged.
Status Prefixed(const Status& s, const std::string& prefix) {
  return Status(s.code(), prefix + s.message());
}

std::string KeyframeDir(int64_t vertex_id) { return "keyframes/" + std::to_string(vertex_id); }

// Reads graph.g2o and checks each vertex and edge, naming its line.
StatusOr<core::G2oGraph> ReadGraph(const std::filesystem::path& dir) {
  StatusOr<std::string> text = internal::ReadBundleFile(dir, "graph.g2o");
  if (!text.ok()) return text.status();
  std::istringstream in(*text);
  StatusOr<core::G2oGraph> graph = core::ParseG2o(in, "graph.g2o");
  if (!graph.ok()) return graph.status();
  if (graph->vertices.empty()) {
    return InvalidArgument("graph.g2o: no VERTEX_SE3:QUAT line; a session needs a vertex");
  }
  std::unordered_map<int64_t, int> line_of;
  for (size_t i = 0; i < graph->vertices.size(); ++i) {
    const core::Vertex& v = graph->vertices[i];
    const std::string where = "graph.g2o:" + std::to_string(graph->vertex_lines[i]) + ": ";
    auto [it, inserted] = line_of.emplace(v.id, graph->vertex_lines[i]);
    if (!inserted) {
      return InvalidArgument(where + "vertex " + std::to_string(v.id) +
                             ": duplicate vertex id (first on line " + std::to_string(it->second) +
                             ")");
    }
    Status s = core::ValidateVertex(v);
    if (!s.ok()) return Prefixed(s, where);
  }
  std::unordered_set<int64_t> ids;
  for (const auto& [id, line] : line_of) ids.insert(id);
  for (size_t i = 0; i < graph->edges.size(); ++i) {
    Status s = core::ValidateEdge(graph->edges[i], ids);
    if (!s.ok()) return Prefixed(s, "graph.g2o:" + std::to_string(graph->edge_lines[i]) + ": ");
  }
  return graph;
}

// Applies labels.csv (required) and vertex_times.csv (optional) to the vertices.
Status ReadVertexAttributes(const std::filesystem::path& dir, std::vector<core::Vertex>* vertices) {
  std::unordered_set<int64_t> ids;
  for (const core::Vertex& v : *vertices) ids.insert(v.id);
  StatusOr<std::string> labels_text = internal::ReadBundleFile(dir, "labels.csv");
  if (!labels_text.ok()) return labels_text.status();
  auto labels = internal::ParseLabelsCsv(*labels_text, ids);
  if (!labels.ok()) return labels.status();
  std::map<int64_t, double> times;
  if (internal::BundleEntryExists(dir, "vertex_times.csv")) {
    StatusOr<std::string> times_text = internal::ReadBundleFile(dir, "vertex_times.csv");
    if (!times_text.ok()) return times_text.status();
    auto parsed = internal::ParseVertexTimesCsv(*times_text, ids);
    if (!parsed.ok()) return parsed.status();
    times = std::move(*parsed);
  }
  for (core::Vertex& v : *vertices) {
    if (auto it = labels->find(v.id); it != labels->end()) v.label = it->second;
    if (auto it = times.find(v.id); it != times.end()) v.timestamp = it->second;
  }
  return Status::Ok();
}

// Rewrites "keyframe 3: depth.png is ..." as "keyframes/3/depth.png is ..." so that the
// message names the file in the bundle.
Status WithKeyframePath(const Status& s, int64_t vertex_id) {
  const std::string prefix = "keyframe " + std::to_string(vertex_id) + ": ";
  std::string msg = s.message();
  if (msg.rfind(prefix, 0) != 0) return Prefixed(s, KeyframeDir(vertex_id) + ": ");
  msg = msg.substr(prefix.size());
  for (const char* file : {"color.png", "depth.png", "right.png"}) {
    if (msg.rfind(file, 0) == 0) return Status(s.code(), KeyframeDir(vertex_id) + "/" + msg);
  }
  return Status(s.code(), KeyframeDir(vertex_id) + "/cloud.ply: " + msg);
}

// keyframes/ is a folder, not a symbolic link, and each entry of it is the folder of a
// vertex of the graph, not a symbolic link either.
Status CheckKeyframeFolders(const std::filesystem::path& dir, const core::SessionHeader& header) {
  std::set<std::string> expected;
  for (const core::Vertex& v : header.vertices) expected.insert(std::to_string(v.id));
  EXOMAP_RETURN_IF_ERROR(internal::RefuseSymlinks(dir, "keyframes"));
  std::error_code ec;
  if (!std::filesystem::is_directory(dir / "keyframes", ec)) {
    return InvalidArgument("keyframes/: missing");
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir / "keyframes", ec)) {
    std::string name = entry.path().filename().string();
    EXOMAP_RETURN_IF_ERROR(internal::RefuseSymlinks(dir, "keyframes/" + name));
    if (name.empty() || name[0] == '.') continue;
    if (!expected.count(name)) {
      return InvalidArgument("keyframes/" + name + ": not the folder of a vertex in graph.g2o");
    }
  }
  if (ec) return InvalidArgument("keyframes/: cannot list: " + ec.message());
  return Status::Ok();
}

}  // namespace

StatusOr<core::CameraCalibration> ReadCameraFile(const std::filesystem::path& session_yaml) {
  // A file named on the command line may be a link; only links inside a bundle are refused.
  std::error_code ec;
  std::filesystem::path file = std::filesystem::canonical(session_yaml, ec);
  if (ec) file = session_yaml;
  StatusOr<std::string> yaml =
      internal::ReadBundleFile(file.parent_path(), file.filename().string());
  if (!yaml.ok()) return yaml.status();
  core::SessionHeader header;
  Status parsed = internal::ParseSessionYaml(*yaml, &header);
  if (!parsed.ok()) return Prefixed(parsed, session_yaml.string() + ": ");
  Status valid = core::ValidateCalibration(header.camera);
  if (!valid.ok()) return Prefixed(valid, session_yaml.string() + ": ");
  return header.camera;
}

StatusOr<core::SessionHeader> ReadBundleHeader(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    return InvalidArgument(dir.string() + ": not a bundle directory");
  }
  core::SessionHeader header;
  StatusOr<std::string> yaml = internal::ReadBundleFile(dir, "session.yaml");
  if (!yaml.ok()) return yaml.status();
  EXOMAP_RETURN_IF_ERROR(internal::ParseSessionYaml(*yaml, &header));
  Status metadata = core::ValidateSessionMetadata(header);
  if (!metadata.ok()) return Prefixed(metadata, "session.yaml: ");
  StatusOr<core::G2oGraph> graph = ReadGraph(dir);
  if (!graph.ok()) return graph.status();
  header.vertices = std::move(graph->vertices);
  header.edges = std::move(graph->edges);
  EXOMAP_RETURN_IF_ERROR(ReadVertexAttributes(dir, &header.vertices));
  Status whole = core::ValidateSessionHeader(header);
  // Only the graph-wide checks (vertex and edge counts) are left to fail here.
  if (!whole.ok()) return Prefixed(whole, "graph.g2o: ");
  return header;
}

StatusOr<core::SessionHeader> OpenBundle(const std::filesystem::path& dir) {
  StatusOr<core::SessionHeader> header = ReadBundleHeader(dir);
  if (!header.ok()) return header.status();
  EXOMAP_RETURN_IF_ERROR(CheckKeyframeFolders(dir, *header));
  return header;
}

StatusOr<core::Keyframe> ReadBundleKeyframe(const std::filesystem::path& dir,
                                            const core::SessionHeader& header, int64_t vertex_id) {
  bool known = false;
  for (const core::Vertex& v : header.vertices) known = known || v.id == vertex_id;
  if (!known)
    return InvalidArgument("vertex " + std::to_string(vertex_id) + " is not in graph.g2o");
  const std::string kdir = KeyframeDir(vertex_id) + "/";
  core::Keyframe keyframe;
  keyframe.vertex_id = vertex_id;
  for (auto [file, out] :
       {std::pair{"color.png", &keyframe.color_png}, std::pair{"depth.png", &keyframe.depth_png}}) {
    StatusOr<std::string> bytes = internal::ReadBundleFile(dir, kdir + file);
    if (!bytes.ok()) return bytes.status();
    *out = std::move(*bytes);
  }
  if (internal::BundleEntryExists(dir, kdir + "right.png")) {
    StatusOr<std::string> bytes = internal::ReadBundleFile(dir, kdir + "right.png");
    if (!bytes.ok()) return bytes.status();
    keyframe.right_png = std::move(*bytes);
  }
  StatusOr<std::string> ply = internal::ReadBundleFile(dir, kdir + "cloud.ply");
  if (!ply.ok()) return ply.status();
  StatusOr<core::LabeledCloud> cloud = core::ParsePly(*ply, kdir + "cloud.ply");
  if (!cloud.ok()) return cloud.status();
  keyframe.cloud = std::move(cloud->points);
  Status valid = core::ValidateKeyframe(keyframe, header.camera);
  if (!valid.ok()) return WithKeyframePath(valid, vertex_id);
  return keyframe;
}

StatusOr<core::Session> ReadBundle(const std::filesystem::path& dir) {
  StatusOr<core::SessionHeader> header = OpenBundle(dir);
  if (!header.ok()) return header.status();
  core::Session session;
  session.header = std::move(*header);
  session.keyframes.reserve(session.header.vertices.size());
  for (const core::Vertex& v : session.header.vertices) {
    StatusOr<core::Keyframe> keyframe = ReadBundleKeyframe(dir, session.header, v.id);
    if (!keyframe.ok()) return keyframe.status();
    session.keyframes.push_back(std::move(*keyframe));
  }
  return session;
}

}  // namespace exomap::client
