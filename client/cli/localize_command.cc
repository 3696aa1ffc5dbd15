#include "client/cli/localize_command.h"

#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "client/bundle/bundle.h"
#include "client/cli/cli_errors.h"
#include "client/exomap_client.h"
#include "client/localization_client.h"
#include "core/common/file_bytes.h"

namespace exomap::client {
namespace {

struct LocalizeArgs {
  std::string color, depth, camera, bundle;
  std::vector<int64_t> vertices;
  bool json = false;
};

nlohmann::json PoseJson(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  const Eigen::Vector3d t = T.translation();
  return {{"x", t.x()}, {"y", t.y()}, {"z", t.z()},
          {"qx", q.x()}, {"qy", q.y()}, {"qz", q.z()}, {"qw", q.w()}};
}

nlohmann::json CovarianceJson(const core::Matrix6d& c) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < 36; ++i) out.push_back(c(i / 6, i % 6));
  return out;
}

nlohmann::json ToJson(const LocalizeAnswer& answer) {
  const core::localization::Localization& r = answer.result;
  nlohmann::json j = {{"status", r.localized() ? "LOCALIZED" : "NOT_LOCALIZED"},
                      {"reason", r.localized() ? "" : core::localization::LocalizeFailureName(r.failure)},
                      {"message", r.reason},
                      {"version", answer.version},
                      {"candidates", r.candidates}};
  if (!r.localized()) return j;
  j["pose"] = PoseJson(r.T_map_base);
  j["covariance"] = CovarianceJson(r.covariance);
  j["t_map_odom"] = PoseJson(r.T_map_odom);
  j["session_id"] = r.matches.empty() ? "" : r.matches.front().session_id;
  j["inliers"] = r.inliers;
  nlohmann::json matches = nlohmann::json::array();
  for (const core::localization::KeyframeMatch& m : r.matches) {
    matches.push_back({{"query_index", m.query_index},
                       {"session_id", m.session_id},
                       {"vertex_id", m.vertex_id},
                       {"inliers", m.inliers}});
  }
  j["matches"] = matches;
  return j;
}

void Print(const LocalizeAnswer& answer, std::ostream& out) {
  const core::localization::Localization& r = answer.result;
  out << "map version " << answer.version << ": ";
  if (!r.localized()) {
    out << "NOT_LOCALIZED (" << core::localization::LocalizeFailureName(r.failure)
        << "): " << r.reason << "\n";
    return;
  }
  const Eigen::Vector3d t = r.T_map_base.translation();
  const Eigen::Vector3d x_axis = r.T_map_base.rotation().col(0);
  const double yaw = std::atan2(x_axis.y(), x_axis.x());
  out << std::fixed << std::setprecision(3) << "LOCALIZED at x " << t.x() << " y " << t.y()
      << " z " << t.z() << " yaw " << yaw << " rad; " << r.inliers << " inliers from "
      << r.matches.size() << " map keyframe(s)";
  if (!r.matches.empty()) out << ", best in session " << r.matches.front().session_id;
  out << "\n  position sigma " << std::setprecision(3)
      << std::sqrt(r.covariance.topLeftCorner<3, 3>().trace()) << " m\n";
}

core::StatusOr<std::vector<LocalizeKeyframe>> QueriesOf(const LocalizeArgs& args,
                                                        core::CameraCalibration* camera) {
  std::vector<LocalizeKeyframe> queries;
  if (!args.bundle.empty()) {
    auto header = ReadBundleHeader(args.bundle);
    if (!header.ok()) return header.status();
    *camera = header->camera;
    for (int64_t vertex : args.vertices) {
      auto query = QueryFromBundle(args.bundle, *header, vertex);
      if (!query.ok()) return query.status();
      queries.push_back(std::move(*query));
    }
    if (queries.size() == 1) queries.front().T_odom_base.reset();
    return queries;
  }
  auto read_camera = ReadCameraFile(args.camera);
  if (!read_camera.ok()) return read_camera.status();
  *camera = *read_camera;
  LocalizeKeyframe query;
  auto color = core::ReadFileBytes(args.color);
  if (!color.ok()) return color.status();
  query.color_png = std::move(*color);
  if (!args.depth.empty()) {
    auto depth = core::ReadFileBytes(args.depth);
    if (!depth.ok()) return depth.status();
    query.depth_png = std::move(*depth);
  }
  queries.push_back(std::move(query));
  return queries;
}

int RunLocalize(const LocalizeArgs& args, const Connection& server) {
  core::CameraCalibration camera;
  auto queries = QueriesOf(args, &camera);
  if (!queries.ok()) return Fail(queries.status());
  ExomapClient channel_owner(server);
  LocalizationClient client(channel_owner.channel());
  auto answer = client.Localize(*queries, camera);
  if (!answer.ok()) return Fail(answer.status());
  if (args.json) {
    std::cout << ToJson(*answer).dump(2) << "\n";
  } else {
    Print(*answer, std::cout);
  }
  return answer->localized() ? 0 : 1;
}

}  // namespace

void AddLocalizeCommand(CLI::App& app, const Connection* server, std::function<int()>* action) {
  auto args = std::make_shared<LocalizeArgs>();
  auto* cmd = app.add_subcommand("localize", "Find a keyframe's pose in the map (Localize)");
  auto* color = cmd->add_option("--color", args->color, "colour (or grey) PNG of the keyframe")
                    ->check(CLI::ExistingFile);
  cmd->add_option("--depth", args->depth, "its 16-bit depth PNG (optional)")
      ->check(CLI::ExistingFile)
      ->needs(color);
  cmd->add_option("--camera", args->camera, "session.yaml holding the camera")
      ->check(CLI::ExistingFile)
      ->needs(color);
  auto* bundle = cmd->add_option("--bundle", args->bundle, "a session bundle to take keyframes from")
                     ->check(CLI::ExistingDirectory)
                     ->excludes(color);
  cmd->add_option("--vertex", args->vertices,
                  "vertex id of the bundle (repeat for several keyframes; the last is now)")
      ->needs(bundle);
  cmd->add_flag("--json", args->json,
                "print status, reason, version, pose, covariance, session_id, inliers as JSON");
  cmd->callback([args, server, action] {
    if (args->bundle.empty() && args->color.empty()) {
      throw CLI::ValidationError("localize", "give --color C.png --camera session.yaml, or "
                                             "--bundle DIR --vertex ID");
    }
    if (!args->color.empty() && args->camera.empty()) {
      throw CLI::ValidationError("--camera", "--color needs --camera session.yaml");
    }
    if (!args->bundle.empty() && args->vertices.empty()) {
      throw CLI::ValidationError("--vertex", "--bundle needs at least one --vertex ID");
    }
    *action = [args, server] { return RunLocalize(*args, *server); };
  });
}

}  // namespace exomap::client
