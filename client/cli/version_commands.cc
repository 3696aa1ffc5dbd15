#include "client/cli/version_commands.h"

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "client/cli/cli_errors.h"
#include "client/cli/cli_checks.h"
#include "client/cli/session_output.h"
#include "client/exomap_client.h"
#include "core/io/ply.h"

namespace exomap::client {
namespace {

struct VersionArgs {
  bool json = false;
  int64_t version = 0;
  std::string id;
  std::string path;
  bool with_maps = false;  // changes: also write before.ply and after.ply
};

nlohmann::json VersionToJson(const MapVersion& v) {
  return {{"version", v.info.version},          {"parent", v.info.parent},
          {"merged_session", v.info.merged_session}, {"created_at_ms", v.info.created_at_ms},
          {"session_count", v.info.session_count}, {"vertex_count", v.info.vertex_count},
          {"is_head", v.info.is_head},          {"active", v.info.active},
          {"has_octree", v.has_octree}};
}

// One line per version; "*" marks the head, "abandoned" the versions a rollback left.
void PrintVersionTable(const std::vector<MapVersion>& versions, int64_t head, std::ostream& out) {
  if (versions.empty()) {
    out << "no map versions yet (nothing merged)\n";
    return;
  }
  out << std::left << std::setw(9) << "VERSION" << std::setw(8) << "PARENT" << std::setw(11)
      << "STATE" << std::setw(10) << "SESSIONS" << std::setw(10) << "VERTICES" << std::setw(8)
      << "OCTREE" << std::setw(22) << "CREATED" << "MERGED SESSION\n";
  for (const MapVersion& v : versions) {
    const std::string state = v.info.is_head ? "head" : v.info.active ? "active" : "abandoned";
    out << std::setw(9) << (std::to_string(v.info.version) + (v.info.is_head ? " *" : ""))
        << std::setw(8) << v.info.parent << std::setw(11) << state << std::setw(10)
        << v.info.session_count << std::setw(10) << v.info.vertex_count << std::setw(8)
        << (v.has_octree ? "yes" : "no") << std::setw(22) << FormatTimeMs(v.info.created_at_ms)
        << v.info.merged_session << "\n";
  }
  out << "head: version " << head << "\n";
}

int ListVersions(ExomapClient& client, const VersionArgs& a) {
  int64_t head = 0;
  auto versions = client.ListVersions(&head);
  if (!versions.ok()) return Fail(versions.status());
  if (a.json) {
    nlohmann::json list = nlohmann::json::array();
    for (const MapVersion& v : *versions) list.push_back(VersionToJson(v));
    std::cout << nlohmann::json{{"head", head}, {"versions", list}}.dump(2) << "\n";
  } else {
    PrintVersionTable(*versions, head, std::cout);
  }
  return 0;
}

int Rollback(ExomapClient& client, const VersionArgs& a) {
  auto result = client.Rollback(a.version);
  if (!result.ok()) return Fail(result.status());
  if (a.json) {
    std::cout << nlohmann::json{{"previous_head", result->previous_head},
                                {"head", result->head},
                                {"rolled_back_sessions", result->rolled_back_sessions}}
                     .dump(2)
              << "\n";
  } else if (result->head == result->previous_head) {
    std::cout << "map version " << result->head << " is already the head; nothing changed\n";
  } else {
    std::cout << "rolled back from version " << result->previous_head << " to version "
              << result->head << "; " << result->rolled_back_sessions.size()
              << " sessions rolled back (their data is kept; `exomap sessions remerge ID` "
                 "merges one again)\n";
    for (const std::string& id : result->rolled_back_sessions) std::cout << "  " << id << "\n";
  }
  return 0;
}

// The version `version` was merged on (0: the empty map); NotFound for an unknown version.
core::StatusOr<int64_t> ParentVersion(ExomapClient& client, int64_t version) {
  auto versions = client.ListVersions();
  if (!versions.ok()) return versions.status();
  for (const MapVersion& v : *versions) {
    if (v.info.version == version) return v.info.parent;
  }
  return core::NotFound("map version " + std::to_string(version) + " is not listed");
}

// Writes the lifelong maps before and after the merge that made `version` as before.ply and
// after.ply (voxel centres), so that `exomap eval changes` can classify the map's points.
core::Status WriteMapsAroundMerge(ExomapClient& client, int64_t version,
                                  const std::filesystem::path& dir) {
  auto parent = ParentVersion(client, version);
  if (!parent.ok()) return parent.status();
  if (*parent == 0) {
    EXOMAP_RETURN_IF_ERROR(core::WritePly(dir / "before.ply", {}));
  } else {
    auto before = client.ExportMap(MapExportFormat::kCloudPly, dir / "before.ply", *parent);
    if (!before.ok()) return before.status();
  }
  auto after = client.ExportMap(MapExportFormat::kCloudPly, dir / "after.ply", version);
  return after.ok() ? core::Status::Ok() : after.status();
}

int Changes(ExomapClient& client, const VersionArgs& a) {
  auto changes = client.GetChanges(a.version);
  if (!changes.ok()) return Fail(changes.status());
  const std::filesystem::path dir(a.path);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Fail(core::InvalidArgument("cannot create " + dir.string() + ": " + ec.message()));
  if (core::Status s = core::WritePly(dir / "added.ply", changes->added); !s.ok()) return Fail(s);
  if (core::Status s = core::WritePly(dir / "removed.ply", changes->removed); !s.ok()) return Fail(s);
  if (a.with_maps) {
    if (core::Status s = WriteMapsAroundMerge(client, changes->version, dir); !s.ok()) return Fail(s);
  }
  if (a.json) {
    std::cout << nlohmann::json{{"version", changes->version},
                                {"resolution", changes->resolution},
                                {"added_voxels", changes->added.size()},
                                {"removed_voxels", changes->removed.size()},
                                {"added_ply", (dir / "added.ply").string()},
                                {"removed_ply", (dir / "removed.ply").string()},
                                {"with_maps", a.with_maps}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << "map version " << changes->version << ": " << changes->added.size()
              << " voxels added, " << changes->removed.size() << " removed ("
              << changes->resolution << " m voxels); wrote " << (dir / "added.ply").string()
              << " and " << (dir / "removed.ply").string()
              << (a.with_maps ? ", with the maps before.ply and after.ply" : "") << "\n";
  }
  return 0;
}

// Exit status 2 when FILE is a directory or in a folder that does not exist.
int Export(ExomapClient& client, const VersionArgs& a, MapExportFormat format) {
  const char* name = format == MapExportFormat::kOctomapBt ? "map.bt" : "map.ply";
  if (const std::string problem = OutputFileProblem(a.path, name); !problem.empty()) {
    return UsageError(problem);
  }
  auto exported = client.ExportMap(format, a.path, a.version);
  if (!exported.ok()) return Fail(exported.status());
  std::cout << "wrote " << a.path << ": map version " << exported->version << ", "
            << exported->bytes << " bytes\n";
  return 0;
}

int Remerge(ExomapClient& client, const VersionArgs& a) {
  auto session = client.RemergeSession(a.id);
  if (!session.ok()) return Fail(session.status());
  if (a.json) {
    std::cout << nlohmann::json{{"session", SummaryToJson(*session)}}.dump(2) << "\n";
  } else {
    std::cout << "queued for merging again: " << session->id << " '" << session->name << "'\n";
  }
  return 0;
}

int Retrain(ExomapClient& client, const VersionArgs& a) {
  auto r = client.RetrainVocabulary();
  if (!r.ok()) return Fail(r.status());
  if (a.json) {
    std::cout << nlohmann::json{{"words", r->words},
                                {"training_sessions", r->training_sessions},
                                {"keyframes_reindexed", r->keyframes_reindexed},
                                {"keyframes_indexed", r->keyframes_indexed},
                                {"seconds", r->seconds}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << "trained a vocabulary of " << r->words << " words from " << r->training_sessions
              << " sessions; re-indexed " << r->keyframes_reindexed << " keyframes ("
              << r->keyframes_indexed << " in the map index) in " << std::fixed
              << std::setprecision(2) << r->seconds << " s\n";
  }
  return 0;
}

}  // namespace

void AddVersionCommands(CLI::App& app, CLI::App& sessions, CLI::App& export_command,
                        const Connection* server, std::function<int()>* action) {
  auto args = std::make_shared<VersionArgs>();
  auto bind = [server, action, args](int (*run)(ExomapClient&, const VersionArgs&)) {
    return [server, action, args, run] {
      *action = [server, args, run] {
        ExomapClient client(*server);
        return run(client, *args);
      };
    };
  };

  auto* versions = app.add_subcommand("versions", "List the map versions");
  versions->require_subcommand(1);
  auto* list = versions->add_subcommand("list", "List every map version, oldest first");
  list->add_flag("--json", args->json, "print JSON");
  list->callback(bind(ListVersions));

  auto* rollback = app.add_subcommand(
      "rollback", "Make an earlier map version head; later sessions become rolled_back");
  rollback->add_option("--to", args->version, "the version to roll back to (0: empty map)")
      ->required()
      ->check(VersionNumber("the empty map"));
  rollback->add_flag("--json", args->json, "print JSON");
  rollback->callback(bind(Rollback));

  auto* changes = app.add_subcommand(
      "changes", "Write a version's added and removed voxels as added.ply and removed.ply");
  changes->add_option("VERSION", args->version, "map version (0: head)")
      ->required()
      ->check(VersionNumber("the head"));
  changes->add_option("--out", args->path, "output directory")->required();
  changes->add_flag("--json", args->json, "print JSON");
  changes->add_flag("--with-maps", args->with_maps,
                    "also write the lifelong map before and after this merge (before.ply, "
                    "after.ply), which `exomap eval changes` uses for the paper's recall");
  changes->callback(bind(Changes));

  auto* remerge = sessions.add_subcommand("remerge", "Merge a rolled-back or rejected session again");
  remerge->add_option("ID", args->id, "session id")->required();
  remerge->add_flag("--json", args->json, "print JSON");
  remerge->callback(bind(Remerge));

  auto* vocabulary = app.add_subcommand("vocabulary", "Manage the place-recognition vocabulary");
  vocabulary->require_subcommand(1);
  auto* retrain = vocabulary->add_subcommand(
      "retrain", "Train a new vocabulary from the merged sessions and re-index every keyframe");
  retrain->add_flag("--json", args->json, "print JSON");
  retrain->callback(bind(Retrain));

  auto* octomap = export_command.add_subcommand(
      "octomap", "The lifelong octree as an OctoMap .bt file (opens in octovis)");
  octomap->add_option("FILE", args->path, "output .bt file")->required();
  octomap->add_option("--version", args->version, "map version (0: head)")
      ->check(VersionNumber("the head"));
  octomap->callback(bind([](ExomapClient& c, const VersionArgs& a) {
    return Export(c, a, MapExportFormat::kOctomapBt);
  }));
  auto* cloud = export_command.add_subcommand(
      "cloud", "The lifelong map's occupied voxel centres as a PLY point cloud");
  cloud->add_option("FILE", args->path, "output .ply file")->required();
  cloud->add_option("--version", args->version, "map version (0: head)")
      ->check(VersionNumber("the head"));
  cloud->callback(bind([](ExomapClient& c, const VersionArgs& a) {
    return Export(c, a, MapExportFormat::kCloudPly);
  }));
}

}  // namespace exomap::client
