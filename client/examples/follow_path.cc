// exomap-follow-path: what an exoskeleton controller does with the client library. Plans
// from --from to --to (or --to-label), prints the plan, and prints a new plan every time
// the map changes (a merge or a rollback), until Ctrl-C.
//
//   exomap-follow-path --server 127.0.0.1:50051 --from 1.0,2.0 --to-label office
//
// With --bundle instead of --from it walks a recorded session bundle as if it were the
// exoskeleton: streams its keyframes with their odometry poses (TrackSession), prints each
// localized pose, plans from "here" once localized and re-plans on every map change, until
// the bundle ends.
//
//   exomap-follow-path --bundle walk/ --to-label office [--speed 1]
//
// Against an exomapd with TLS and tokens add --tls-ca ca.pem and EXOMAP_TOKEN (or --token).

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "client/bundle/bundle.h"
#include "client/cli/connection_flags.h"
#include "client/exomap_client.h"
#include "client/localization_client.h"
#include "client/navigation_client.h"

namespace {

using exomap::client::MapEvent;
using exomap::client::PlanGoal;
using exomap::client::PlanResult;

// Parses "X,Y".
bool ParsePoint(const std::string& text, Eigen::Vector2d* p) {
  std::istringstream in(text);
  char comma = 0;
  return static_cast<bool>(in >> p->x() >> comma >> p->y()) && comma == ',' && in.peek() == EOF;
}

std::mutex print_mutex;  // plans print from the re-planning thread, poses from the main one

void PrintPlan(const exomap::core::StatusOr<PlanResult>& plan, const MapEvent& trigger) {
  std::lock_guard<std::mutex> lock(print_mutex);
  std::cout << "map version " << trigger.version << " (" << exomap::core::merge::MapEventKindName(trigger.kind) << "): ";
  if (!plan.ok()) {
    std::cout << "error: " << plan.status().ToString() << "\n" << std::flush;
    return;
  }
  std::cout << exomap::client::PlanStatusProtoName(plan->status);
  if (plan->ok()) {
    std::cout << ", " << std::fixed << std::setprecision(2) << plan->length << " m, "
              << plan->waypoints.size() << " waypoints";
    if (!plan->places.empty()) {
      std::cout << ", through";
      for (const std::string& place : plan->places) std::cout << " " << place;
    }
  } else {
    std::cout << ": " << plan->message;
  }
  std::cout << "\n" << std::flush;
}

void PrintLocalization(int64_t index, const exomap::client::LocalizeAnswer& answer) {
  std::lock_guard<std::mutex> lock(print_mutex);
  std::cout << "keyframe " << index << ": ";
  if (!answer.localized()) {
    std::cout << "NOT_LOCALIZED ("
              << exomap::core::localization::LocalizeFailureName(answer.result.failure)
              << ")\n" << std::flush;
    return;
  }
  const Eigen::Vector3d t = answer.result.T_map_base.translation();
  const Eigen::Vector3d x_axis = answer.result.T_map_base.rotation().col(0);
  std::cout << std::fixed << std::setprecision(2) << "LOCALIZED x " << t.x() << " y " << t.y()
            << " yaw " << std::atan2(x_axis.y(), x_axis.x()) << " (map version "
            << answer.version << ", " << answer.result.inliers << " inliers)\n"
            << std::flush;
}

// Walks the bundle's keyframes through a Navigator; plans and re-plans from "here" once
// localized. Returns the exit status: 0 when it was localized at least once.
int WalkBundle(const exomap::client::Connection& server, const std::string& dir, const PlanGoal& goal,
               double speed) {
  auto header = exomap::client::ReadBundleHeader(dir);
  if (!header.ok()) {
    std::cerr << "exomap-follow-path: " << header.status().ToString() << "\n";
    return 1;
  }
  exomap::client::ExomapClient channel_owner(server);
  exomap::client::NavigationClient navigation(channel_owner.channel());
  exomap::client::LocalizationClient localization(channel_owner.channel());
  exomap::client::Navigator navigator(localization, navigation, header->camera);
  std::thread replanning;
  bool localized_once = false;
  double previous_time = header->vertices.empty() ? 0 : header->vertices.front().timestamp;
  for (size_t i = 0; i < header->vertices.size(); ++i) {
    const exomap::core::Vertex& vertex = header->vertices[i];
    if (speed > 0 && vertex.timestamp > previous_time) {
      std::this_thread::sleep_for(
          std::chrono::duration<double>((vertex.timestamp - previous_time) / speed));
    }
    previous_time = vertex.timestamp;
    auto keyframe = exomap::client::QueryFromBundle(dir, *header, vertex.id);
    if (!keyframe.ok()) {
      std::cerr << "exomap-follow-path: " << keyframe.status().ToString() << "\n";
      break;
    }
    auto answer = navigator.AddKeyframe(*keyframe);
    if (!answer.ok()) {
      std::cerr << "exomap-follow-path: " << answer.status().ToString() << "\n";
      break;
    }
    PrintLocalization(static_cast<int64_t>(i), *answer);
    if (answer->localized() && !localized_once) {
      localized_once = true;
      replanning = std::thread([&] {
        exomap::core::Status ended = navigator.RunReplanning(goal, PrintPlan);
        if (!ended.ok()) std::cerr << "exomap-follow-path: " << ended.ToString() << "\n";
      });
    }
  }
  navigator.StopReplanning();
  if (replanning.joinable()) replanning.join();
  navigator.Finish();
  if (!localized_once) std::cerr << "exomap-follow-path: never localized in the map\n";
  return localized_once ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"exomap-follow-path: plan on exomapd's map and re-plan when it changes"};
  exomap::client::Connection server;
  std::string from, to, to_label, bundle;
  double speed = 0;
  exomap::client::AddConnectionFlags(app, &server);
  auto* from_opt = app.add_option("--from", from, "start X,Y in the map frame (metres)");
  auto* bundle_opt = app.add_option("--bundle", bundle,
                                    "walk this recorded bundle instead of starting at --from")
                         ->check(CLI::ExistingDirectory);
  from_opt->excludes(bundle_opt);
  app.add_option("--speed", speed,
                 "with --bundle: 1 replays at the recorded pace, 0 as fast as answers come")
      ->capture_default_str();
  auto* to_opt = app.add_option("--to", to, "goal X,Y in the map frame (metres)");
  auto* label_opt = app.add_option("--to-label", to_label, "goal place label, e.g. office");
  to_opt->excludes(label_opt);
  CLI11_PARSE(app, argc, argv);
  if (exomap::core::Status connection = exomap::client::FinishConnectionFlags(&server);
      !connection.ok()) {
    std::cerr << "exomap-follow-path: " << connection.message() << "\n";
    return 2;
  }
  if (from.empty() == bundle.empty()) {
    std::cerr << "exomap-follow-path: give --from X,Y or --bundle DIR\n";
    return 2;
  }
  Eigen::Vector2d start = Eigen::Vector2d::Zero(), goal;
  if ((!from.empty() && !ParsePoint(from, &start)) || (!to.empty() && !ParsePoint(to, &goal))) {
    std::cerr << "exomap-follow-path: points are X,Y, e.g. --from 1.5,-2\n";
    return 2;
  }
  if (to.empty() && to_label.empty()) {
    std::cerr << "exomap-follow-path: give --to X,Y or --to-label LABEL\n";
    return 2;
  }
  const PlanGoal plan_goal = to.empty() ? PlanGoal::Label(to_label) : PlanGoal::Point(goal);
  if (!bundle.empty()) return WalkBundle(server, bundle, plan_goal, speed);

  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  exomap::client::NavigationClient client(server);
  exomap::client::Replanner replanner(client, start, plan_goal, PrintPlan);
  replanner.OnWatchError([](const exomap::core::Status& s) {
    std::cerr << "exomap-follow-path: " << s.ToString() << " (retrying)\n";
  });
  std::thread stopper([&] {
    int signal_number = 0;
    sigwait(&signals, &signal_number);
    replanner.Stop();
  });
  exomap::core::Status ended = replanner.Run();
  if (!ended.ok()) {
    std::cerr << "exomap-follow-path: " << ended.ToString() << "\n";
    pthread_kill(stopper.native_handle(), SIGTERM);
    stopper.join();
    return 1;
  }
  stopper.join();
  return 0;
}
