// `exomap export graph FILE.g2o`: the head version's multi-session pose graph in g2o text
// form, for g2o, GTSAM, Ceres or a viewer. Vertex ids are made unique across sessions; a
// comment line per session says which ids are its own (docs/api.md, "export graph").

#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "client/cli/cli_checks.h"
#include "client/cli/cli_errors.h"
#include "client/cli/export_graph_command.h"
#include "client/exomap_client.h"
#include "core/common/file_bytes.h"
#include "core/io/g2o.h"

namespace exomap::client {
namespace {

struct ExportGraphArgs {
  std::string file;
};

// One session of the head version: its optimised poses, merge-made edges and own edges.
struct GraphSession {
  std::string id;
  Trajectory trajectory;
  std::vector<core::Edge> edges;  // odometry and loop edges as uploaded
  int64_t first_id = 0;           // g2o id of its first vertex
};

// The sessions in the head version (merged or disconnected), in upload order, all read at
// one map version; UNAVAILABLE when a merge or rollback committed while they were read.
core::StatusOr<std::vector<GraphSession>> FetchHeadGraph(ExomapClient& client) {
  core::StatusOr<std::vector<core::SessionSummary>> sessions = client.ListSessions();
  if (!sessions.ok()) return sessions.status();
  std::vector<GraphSession> graph;
  int64_t next_id = 0;
  for (const core::SessionSummary& s : *sessions) {
    if (s.state != core::SessionState::kMerged && s.state != core::SessionState::kDisconnected) {
      continue;
    }
    core::StatusOr<Trajectory> trajectory = client.GetTrajectory(s.id);
    if (!trajectory.ok()) return trajectory.status();
    core::StatusOr<SessionDetails> details = client.GetSession(s.id, /*include_graph=*/true);
    if (!details.ok()) return details.status();
    if (!graph.empty() && trajectory->map_version != graph.front().trajectory.map_version) {
      return core::Status(core::StatusCode::kUnavailable,
                          "the map changed while the graph was read (a merge or rollback "
                          "committed); run the export again");
    }
    const int64_t count = static_cast<int64_t>(trajectory->poses.size());
    graph.push_back({s.id, std::move(trajectory).value(), details->header->edges, next_id});
    next_id += count;
  }
  if (graph.empty()) {
    return core::Status(core::StatusCode::kFailedPrecondition,
                        "the map is empty: no merged session to export");
  }
  return graph;
}

// The g2o vertices and edges of `graph`: vertex i of a session (its i-th pose, the order of
// `export poses`) gets id first_id + i; every session's own edges, then each merge-made
// edge once (it is listed under the session it points to).
core::StatusOr<std::pair<std::vector<core::Vertex>, std::vector<core::Edge>>> ToG2o(
    const std::vector<GraphSession>& graph) {
  std::map<core::MapVertexKey, int64_t> global;
  std::vector<core::Vertex> vertices;
  for (const GraphSession& s : graph) {
    for (size_t i = 0; i < s.trajectory.poses.size(); ++i) {
      core::Vertex v;
      v.id = s.first_id + static_cast<int64_t>(i);
      v.T_m_b = s.trajectory.poses[i].T_map_base;
      global[{s.id, s.trajectory.poses[i].vertex_id}] = v.id;
      vertices.push_back(v);
    }
  }
  auto map_id = [&](const std::string& session, int64_t vertex, int64_t* out) {
    auto it = global.find({session, vertex});
    if (it == global.end()) return false;
    *out = it->second;
    return true;
  };
  std::vector<core::Edge> edges;
  for (const GraphSession& s : graph) {
    for (core::Edge e : s.edges) {
      if (!map_id(s.id, e.from, &e.from) || !map_id(s.id, e.to, &e.to)) {
        return core::Status(core::StatusCode::kInternal,
                            "session " + s.id + " has an edge to a vertex without a pose");
      }
      edges.push_back(e);
    }
  }
  for (const GraphSession& s : graph) {
    for (const core::InterSessionEdge& m : s.trajectory.map_edges) {
      if (m.to_session != s.id) continue;  // listed again under its own session
      core::Edge e;
      if (!map_id(m.from_session, m.from_vertex, &e.from) ||
          !map_id(m.to_session, m.to_vertex, &e.to)) {
        return core::Status(core::StatusCode::kUnavailable,
                            "an inter-session edge of " + s.id +
                                " names a session not in the map; run the export again");
      }
      e.T_from_to = m.T_from_to;
      e.information = m.information;
      e.kind = core::EdgeKind::kInterSession;
      edges.push_back(e);
    }
  }
  return std::make_pair(std::move(vertices), std::move(edges));
}

// Writes the file whole or not at all (FILE.partial, renamed when complete).
core::Status WriteGraphFile(const std::string& file, const std::vector<GraphSession>& graph,
                            const std::vector<core::Vertex>& vertices,
                            const std::vector<core::Edge>& edges) {
  return core::WriteFileWhole(file, [&](std::ostream& out) {
    out << "# exomap map version " << graph.front().trajectory.map_version << ": "
        << graph.size() << " sessions, " << vertices.size() << " vertices, " << edges.size()
        << " edges\n";
    for (const GraphSession& s : graph) {
      out << "# session " << s.id << " first_id " << s.first_id << " vertices "
          << s.trajectory.poses.size() << (s.trajectory.disconnected ? " disconnected" : "")
          << "\n";
    }
    core::WriteG2o(out, vertices, edges);
    return core::Status::Ok();
  });
}

int RunExportGraph(const ExportGraphArgs& args, const Connection& server) {
  if (const std::string problem = OutputFileProblem(args.file, "map.g2o"); !problem.empty()) {
    return UsageError(problem);
  }
  ExomapClient client(server);
  auto graph = FetchHeadGraph(client);
  if (!graph.ok()) return Fail(graph.status());
  auto g2o = ToG2o(*graph);
  if (!g2o.ok()) return Fail(g2o.status());
  core::Status written = WriteGraphFile(args.file, *graph, g2o->first, g2o->second);
  if (!written.ok()) return Fail(written);
  std::cout << "wrote map version " << graph->front().trajectory.map_version << " ("
            << graph->size() << " sessions, " << g2o->first.size() << " vertices, "
            << g2o->second.size() << " edges) to " << args.file << "\n";
  return 0;
}

}  // namespace

void AddExportGraphCommand(CLI::App& export_command, const Connection* server,
                           std::function<int()>* action) {
  auto args = std::make_shared<ExportGraphArgs>();
  auto* cmd = export_command.add_subcommand(
      "graph", "The head version's multi-session pose graph as g2o (VERTEX_SE3:QUAT, "
               "EDGE_SE3:QUAT; a '# session ID first_id N' line per session)");
  cmd->add_option("FILE", args->file, "output .g2o file")->required();
  cmd->callback([args, server, action] {
    *action = [args, server] { return RunExportGraph(*args, *server); };
  });
}

}  // namespace exomap::client
