// exomap-follow-path: what an exoskeleton controller does with the client library. Plans
// from --from to --to (or --to-label), prints the plan, and prints a new plan every time
// the map changes (a merge or a rollback), until Ctrl-C.
//
//   exomap-follow-path --server 127.0.0.1:50051 --from 1.0,2.0 --to-label office

#include <CLI/CLI.hpp>

#include <csignal>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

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

void PrintPlan(const exomap::core::StatusOr<PlanResult>& plan, const MapEvent& trigger) {
  std::cout << "map version " << trigger.version << " (" << trigger.kind << "): ";
  if (!plan.ok()) {
    std::cout << "error: " << plan.status().ToString() << "\n" << std::flush;
    return;
  }
  std::cout << exomap::client::PlanStatusName(plan->status);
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"exomap-follow-path: plan on exomapd's map and re-plan when it changes"};
  std::string server = "127.0.0.1:50051", from, to, to_label;
  app.add_option("--server", server, "exomapd address HOST:PORT")->capture_default_str();
  app.add_option("--from", from, "start X,Y in the map frame (metres)")->required();
  auto* to_opt = app.add_option("--to", to, "goal X,Y in the map frame (metres)");
  auto* label_opt = app.add_option("--to-label", to_label, "goal place label, e.g. office");
  to_opt->excludes(label_opt);
  app.require_option(2, 3);
  CLI11_PARSE(app, argc, argv);
  Eigen::Vector2d start, goal;
  if (!ParsePoint(from, &start) || (!to.empty() && !ParsePoint(to, &goal))) {
    std::cerr << "exomap-follow-path: points are X,Y, e.g. --from 1.5,-2\n";
    return 2;
  }
  if (to.empty() && to_label.empty()) {
    std::cerr << "exomap-follow-path: give --to X,Y or --to-label LABEL\n";
    return 2;
  }

  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  exomap::client::NavigationClient client(server);
  exomap::client::Replanner replanner(
      client, start, to.empty() ? PlanGoal::Label(to_label) : PlanGoal::Point(goal), PrintPlan);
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
