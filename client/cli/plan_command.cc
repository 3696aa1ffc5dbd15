// `exomap plan`: a path on the head map version, printed for people or as JSON, optionally
// drawn over the terrain as a PNG.

#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "client/cli/cli_errors.h"
#include "client/cli/navigation_commands.h"
#include "client/navigation_client.h"
#include "core/terrain/terrain_export.h"

namespace exomap::client {
namespace {

struct PlanArgs {
  std::string from, to, to_label, png;
  bool json = false;
};

// Parses "X,Y" (metres): two finite numbers and a comma; nullopt otherwise.
std::optional<Eigen::Vector2d> ParsePoint(const std::string& text) {
  std::istringstream in(text);
  Eigen::Vector2d p;
  char comma = 0;
  if (!(in >> p.x() >> comma >> p.y()) || comma != ',' || in.peek() != EOF || !p.allFinite()) {
    return std::nullopt;
  }
  return p;
}

// Checks a point argument while the command line is parsed, so that a bad one is a usage
// error: "--from: must be X,Y in metres, e.g. 1.5,-2; got 'bad'".
CLI::Validator MapPoint() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (ParsePoint(text)) return "";
        return "must be X,Y in metres, e.g. 1.5,-2; got '" + text + "'";
      },
      "X,Y", "MapPoint");
}

nlohmann::json ToJson(const PlanResult& plan) {
  nlohmann::json waypoints = nlohmann::json::array();
  for (const Waypoint& w : plan.waypoints) {
    waypoints.push_back({{"x", w.x}, {"y", w.y}, {"z", w.z}, {"yaw", w.yaw}});
  }
  return {{"status", PlanStatusProtoName(plan.status)},
          {"message", plan.message},
          {"length", plan.length},
          {"version", plan.version},
          {"goal", {{"x", plan.goal.x()}, {"y", plan.goal.y()}}},
          {"places", plan.places},
          {"waypoints", waypoints}};
}

void PrintPlan(const PlanResult& plan, std::ostream& out) {
  out << "map version " << plan.version << ": " << PlanStatusProtoName(plan.status);
  if (!plan.ok()) {
    out << ": " << plan.message << "\n";
    return;
  }
  out << std::fixed << std::setprecision(2) << ", " << plan.length << " m, "
      << plan.waypoints.size() << " waypoints\n";
  if (!plan.places.empty()) {
    out << "passes:";
    for (size_t i = 0; i < plan.places.size(); ++i) out << (i ? " -> " : " ") << plan.places[i];
    out << "\n";
  }
  for (const Waypoint& w : plan.waypoints) {
    out << "  x " << w.x << "  y " << w.y << "  z " << w.z << "  yaw " << w.yaw << "\n";
  }
}

// Draws the path over the terrain of the version it was planned on.
core::Status WritePlanPng(NavigationClient& client, const PlanResult& plan, const std::string& file) {
  core::StatusOr<ElevationResult> terrain = client.GetElevationMap(std::nullopt, plan.version);
  if (!terrain.ok()) return terrain.status();
  std::vector<Eigen::Vector2d> path;
  for (const Waypoint& w : plan.waypoints) path.emplace_back(w.x, w.y);
  return core::terrain::WriteTerrainPng(terrain->map, {}, path, file);
}

// `args` were checked when parsed (MapPoint), so their points parse.
int RunPlan(const PlanArgs& args, const Connection& server) {
  const Eigen::Vector2d start = ParsePoint(args.from).value();
  PlanGoal goal = PlanGoal::Label(args.to_label);
  if (!args.to.empty()) goal = PlanGoal::Point(ParsePoint(args.to).value());
  NavigationClient client(server);
  core::StatusOr<PlanResult> plan = client.PlanTo(start, goal);
  if (!plan.ok()) return Fail(plan.status());
  if (args.json) {
    std::cout << ToJson(*plan).dump(2) << "\n";
  } else {
    PrintPlan(*plan, std::cout);
  }
  if (!args.png.empty() && plan->ok()) {
    core::Status drawn = WritePlanPng(client, *plan, args.png);
    if (!drawn.ok()) return Fail(drawn);
    if (!args.json) std::cout << "wrote " << args.png << "\n";
  }
  return plan->ok() ? 0 : 1;
}

}  // namespace

void AddPlanCommand(CLI::App& app, const Connection* server, std::function<int()>* action) {
  auto args = std::make_shared<PlanArgs>();
  auto* plan = app.add_subcommand("plan", "Plan a path on the map (PlanPath)");
  plan->add_option("--from", args->from, "start X,Y in the map frame (metres)")
      ->required()
      ->check(MapPoint());
  auto* to =
      plan->add_option("--to", args->to, "goal X,Y in the map frame (metres)")->check(MapPoint());
  auto* label = plan->add_option("--to-label", args->to_label, "goal place label, e.g. office");
  to->excludes(label);
  label->excludes(to);
  plan->add_flag("--json", args->json, "print status, length, waypoints, version, places as JSON");
  plan->add_option("--png", args->png, "also draw the path over the terrain into this PNG");
  plan->callback([args, server, action, plan] {
    if (args->to.empty() && args->to_label.empty()) {
      throw CLI::RequiredError("--to or --to-label");
    }
    *action = [args, server] { return RunPlan(*args, *server); };
  });
}

}  // namespace exomap::client
