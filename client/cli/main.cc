// exomap: the command-line tool for exomapd (upload, sessions, bundles).
// Errors go to stderr as one line, "exomap: <code>: <message>", with exit status 1; usage
// errors exit with 2 (client/cli/cli_errors.h).

#include <CLI/CLI.hpp>
#include <array>

#include <cstdlib>
#include <iostream>
#include <random>

#include "client/bundle/bundle.h"
#include "client/bundle/synthetic_bundle.h"
#include "client/cli/cli_checks.h"
#include "client/cli/cli_errors.h"
#include "client/cli/connection_flags.h"
#include "client/cli/eval_command.h"
#include "client/cli/export_graph_command.h"
#include "client/cli/import_command.h"
#include "client/cli/localize_command.h"
#include "client/cli/merge_progress.h"
#include "client/cli/navigation_commands.h"
#include "core/common/uuid.h"
#include "client/cli/session_output.h"
#include "client/cli/version_commands.h"
#include "client/exomap_client.h"
#include "core/io/tum.h"

namespace exomap::client {
namespace {

struct Options {
  Connection server;  // --server, --tls-*, --token
  bool json = false;
  std::string dir;
  std::string id;
  bool graph = false;
  bool wait = false;
  std::string file;
  int keyframes = 5;
  uint32_t seed = 1;
  bool seeded = false;  // --seed was given: the bundle, id included, is the seed's
};

int Upload(const Options& o) {
  ExomapClient client(o.server);
  const bool show_progress = !o.json && isatty(fileno(stderr));
  auto result = client.UploadBundle(o.dir, [&](int sent, int total) {
    if (show_progress) std::cerr << "\ruploading keyframe " << sent << "/" << total << std::flush;
  });
  if (show_progress) std::cerr << "\n";
  if (!result.ok()) return Fail(result.status());
  if (o.wait) {
    if (!o.json) {
      std::cout << (result->already_stored ? "already stored: " : "stored: ") << result->session.id
                << "\n";
    }
    return FollowMerge(client, result->session.id, o.json);
  }
  if (o.json) {
    nlohmann::json j = SummaryToJson(result->session);
    std::cout << nlohmann::json{{"session", j}, {"already_stored", result->already_stored}}.dump(2)
              << "\n";
  } else {
    std::cout << (result->already_stored ? "already stored: " : "stored: ") << result->session.id
              << " '" << result->session.name << "' (" << result->session.vertex_count
              << " vertices, " << result->session.keyframe_count << " keyframes)\n";
  }
  return 0;
}

// Follows one session's merge until it ends (see FollowMerge); exit 0 when it is in the map.
int WatchSession(const Options& o) {
  ExomapClient client(o.server);
  return FollowMerge(client, o.id, o.json);
}

int ListSessions(const Options& o) {
  ExomapClient client(o.server);
  auto sessions = client.ListSessions();
  if (!sessions.ok()) return Fail(sessions.status());
  if (o.json) {
    nlohmann::json list = nlohmann::json::array();
    for (const core::SessionSummary& s : *sessions) list.push_back(SummaryToJson(s));
    std::cout << nlohmann::json{{"sessions", list}}.dump(2) << "\n";
  } else {
    PrintSessionTable(*sessions, std::cout);
  }
  return 0;
}

int ShowSession(const Options& o) {
  ExomapClient client(o.server);
  auto details = client.GetSession(o.id, /*include_graph=*/true);
  if (!details.ok()) return Fail(details.status());
  if (o.json) {
    nlohmann::json j = {{"session", SummaryToJson(details->summary)}};
    if (o.graph) j["graph"] = HeaderToJson(*details->header);
    std::cout << j.dump(2) << "\n";
  } else {
    PrintSessionDetails(details->summary, &*details->header, std::cout);
  }
  return 0;
}

int DeleteSession(const Options& o) {
  ExomapClient client(o.server);
  auto deleted = client.DeleteSession(o.id);
  if (!deleted.ok()) return Fail(deleted.status());
  if (o.json) {
    std::cout << nlohmann::json{{"deleted", SummaryToJson(*deleted)}}.dump(2) << "\n";
  } else {
    std::cout << "deleted: " << deleted->id << " '" << deleted->name << "'\n";
  }
  return 0;
}

int ExportPoses(const Options& o) {
  if (const std::string problem = OutputFileProblem(o.file, "poses.txt"); !problem.empty()) {
    return UsageError(problem);
  }
  ExomapClient client(o.server);
  auto trajectory = client.GetTrajectory(o.id);
  if (!trajectory.ok()) return Fail(trajectory.status());
  bool index_as_time = false;
  const std::vector<core::StampedPose> poses = PosesForTum(trajectory->poses, &index_as_time);
  core::Status written = core::WriteTumFile(o.file, poses);
  if (!written.ok()) return Fail(written);
  std::cout << "wrote " << poses.size() << " poses of session " << o.id << " (map version "
            << trajectory->map_version << (trajectory->disconnected ? ", disconnected" : "")
            << (index_as_time ? "; no timestamps in the session, t is the keyframe index" : "")
            << ") to " << o.file << "\n";
  return 0;
}

int Health(const Options& o) {
  ExomapClient client(o.server);
  auto serving = client.IsServing();
  if (!serving.ok()) return Fail(serving.status());
  std::cout << (*serving ? "SERVING" : "NOT_SERVING") << "\n";
  return *serving ? 0 : 1;
}

// A random RFC 4122 version 4 UUID.
std::string RandomUuid() {
  std::random_device device;
  std::uniform_int_distribution<int> byte(0, 255);
  std::array<uint8_t, 16> b;
  for (uint8_t& x : b) x = static_cast<uint8_t>(byte(device));
  return core::UuidFromBytes(b);
}

// Without --seed every run writes a session of its own (a random id), so that two generated
// bundles upload as two sessions; with --seed the bundle is the seed's, byte for byte.
int GenerateBundle(const Options& o) {
  SyntheticSessionOptions options;
  options.keyframes = o.keyframes;
  options.seed = o.seed;
  if (!o.seeded) options.id = RandomUuid();
  core::Session session = MakeSyntheticSession(options);
  core::Status written = WriteBundle(session, o.dir);
  if (!written.ok()) return Fail(written);
  std::cout << "wrote " << o.dir << ": session " << session.header.id << ", "
            << session.keyframes.size() << " keyframes\n";
  return 0;
}

int ValidateBundle(const Options& o) {
  auto session = ReadBundle(o.dir);
  if (!session.ok()) return Fail(session.status());
  std::cout << o.dir << ": valid session " << session->header.id << " ("
            << session->header.vertices.size() << " vertices, " << session->header.edges.size()
            << " edges)\n";
  return 0;
}

}  // namespace
}  // namespace exomap::client

int main(int argc, char** argv) {
  using namespace exomap::client;
  CLI::App app{"exomap: command-line tool for the exomap map server"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "exomap " EXOMAP_VERSION);
  Options o;
  int (*action)(const Options&) = nullptr;
  std::function<int()> eval_action;
  AddEvalCommands(app, &eval_action);
  std::function<int()> navigation_action;
  AddPlanCommand(app, &o.server, &navigation_action);
  AddLocalizeCommand(app, &o.server, &navigation_action);

  auto* upload = app.add_subcommand("upload", "Upload a session bundle directory");
  upload->add_option("DIR", o.dir, "session bundle directory")->required()->check(CLI::ExistingDirectory);
  upload->add_flag("--json", o.json, "print the result as JSON");
  upload->add_flag("--wait", o.wait,
                  "follow the merge into the map (progress on stderr) and print its outcome");
  upload->callback([&] { action = Upload; });

  auto* sessions = app.add_subcommand("sessions", "List, show, watch and delete stored sessions");
  sessions->require_subcommand(1);
  auto* list = sessions->add_subcommand("list", "List stored sessions in upload order");
  list->add_flag("--json", o.json, "print JSON");
  list->callback([&] { action = ListSessions; });
  auto* show = sessions->add_subcommand("show", "Show one session");
  show->add_option("ID", o.id, "session id")->required();
  show->add_flag("--json", o.json, "print JSON");
  show->add_flag("--graph", o.graph, "with --json: include vertices and edges");
  show->callback([&] { action = ShowSession; });
  auto* del = sessions->add_subcommand("delete", "Delete a session and all its data");
  del->add_option("ID", o.id, "session id")->required();
  del->add_flag("--json", o.json, "print JSON");
  del->callback([&] { action = DeleteSession; });
  auto* watch = sessions->add_subcommand(
      "watch", "Follow a session's merge until it ends and print its state (exit 0: merged or "
               "disconnected, 1: rejected or rolled back); a session already done is reported at once");
  watch->add_option("ID", o.id, "session id")->required();
  watch->add_flag("--json", o.json, "print the outcome as JSON (no progress)");
  watch->callback([&] { action = WatchSession; });

  auto* bundle = app.add_subcommand("bundle", "Make and check session bundles locally");
  bundle->require_subcommand(1);
  auto* generate = bundle->add_subcommand("generate", "Write a small synthetic test session");
  generate->add_option("DIR", o.dir, "output directory")->required();
  generate->add_option("--keyframes", o.keyframes, "number of keyframes")->check(WholeNumberIn(1, 1000));
  generate->add_option("--seed", o.seed,
                       "random seed: the same seed writes the same bundle, session id included "
                       "(without it each run writes a new session id)")
      ->each([&o](const std::string&) { o.seeded = true; });
  generate->callback([&] { action = GenerateBundle; });
  auto* validate = bundle->add_subcommand("validate", "Check a bundle as the server would");
  validate->add_option("DIR", o.dir, "session bundle directory")->required();
  validate->callback([&] { action = ValidateBundle; });
  std::function<int()> import_action;
  AddBundleImportCommand(*bundle, &import_action);

  auto* exp = app.add_subcommand("export", "Export parts of the map to files");
  exp->require_subcommand(1);
  auto* poses = exp->add_subcommand(
      "poses", "A session's optimised poses in the map frame (TUM); a session without "
               "timestamps gets the keyframe index 0, 1, 2, ... as t, so two exports of it "
               "match in `exomap eval trajectory`");
  poses->add_option("--session", o.id, "session id")->required();
  poses->add_option("FILE", o.file, "output TUM file")->required();
  poses->callback([&] { action = ExportPoses; });
  AddExportElevationCommand(*exp, &o.server, &navigation_action);
  AddExportGraphCommand(*exp, &o.server, &navigation_action);
  std::function<int()> version_action;
  AddVersionCommands(app, *sessions, *exp, &o.server, &version_action);

  auto* health = app.add_subcommand("health", "Ask exomapd's standard gRPC health service");
  health->callback([&] { action = Health; });

  AddConnectionFlagsEverywhere(app, &o.server);  // after the last subcommand
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return ExitOnParseError(app, e);
  }
  if (exomap::core::Status connection = FinishConnectionFlags(&o.server); !connection.ok()) {
    return UsageError(connection.message());
  }
  SetServerAddressForErrors(o.server.address);
  if (eval_action) return eval_action();
  if (import_action) return import_action();
  if (navigation_action) return navigation_action();
  if (version_action) return version_action();
  return action ? action(o) : 2;
}
