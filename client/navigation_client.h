#pragma once
// The controller library: what an exoskeleton controller links to plan paths on exomapd's
// map and re-plan when the map changes (MapService.PlanPath, WatchMap, GetElevationMap).
// Every call returns a core::Status carrying the server's code and message.

#include <grpcpp/grpcpp.h>

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "api/events.h"
#include "api/plan.h"
#include "client/connection.h"
#include "core/common/status.h"
#include "core/planning/roadmap.h"
#include "core/terrain/elevation_map.h"

namespace exomap::v1 {
class PlanPathRequest;
}  // namespace exomap::v1

namespace exomap::client {

struct MapStub;  // the generated stub, defined in client/stubs.h

// Why a plan has, or has no, path (exomap.v1.PlanStatus): core's planner status.
using PlanStatus = core::planning::PlanStatus;

// "OK", "START_NOT_TRAVERSABLE", ... (the proto names without the prefix).
using api::PlanStatusProtoName;

// A path and where it goes, or why there is none.
using api::PlanResult;
using api::Waypoint;

// An x-y box of the map frame: (min corner, max corner).
using Region = core::planning::Region;

// A new head map version (exomap.v1.MapEvent).
using api::MapEvent;

// The layers of (a region of) a map version's elevation map.
struct ElevationResult {
  int64_t version = 0;
  core::terrain::ElevationMap map;
};

// Where to go: a point, or a place label (the server picks the place nearest the start).
struct PlanGoal {
  std::optional<Eigen::Vector2d> point;
  std::string label;
  static PlanGoal Point(const Eigen::Vector2d& p) { return {p, ""}; }
  static PlanGoal Label(const std::string& l) { return {std::nullopt, l}; }
};

struct NavigationOptions {
  std::chrono::milliseconds plan_timeout{3000};  // deadline of one PlanPath call
  std::chrono::seconds call_timeout{30};         // GetElevationMap
  int64_t max_message_bytes = 64ll << 20;
};

// Cancels a running WatchMap from any thread (e.g. the controller's shutdown).
class WatchCanceller {
 public:
  // Ends the watch it is attached to, now or as soon as it starts.
  void Cancel();
  bool cancelled() const { return cancelled_; }

 private:
  friend class NavigationClient;
  void Attach(grpc::ClientContext* context);
  void Detach();

  std::mutex mutex_;
  grpc::ClientContext* context_ = nullptr;
  std::atomic<bool> cancelled_{false};
};

class NavigationClient {
 public:
  // A client for "host:port"; connecting is lazy (the first call reports failures).
  explicit NavigationClient(const std::string& address, const NavigationOptions& options = {});
  // A client for a connection (TLS and token as it says); lazy as above.
  explicit NavigationClient(const Connection& connection, const NavigationOptions& options = {});
  // A client on an existing channel (e.g. ExomapClient::channel()).
  explicit NavigationClient(std::shared_ptr<grpc::Channel> channel,
                            const NavigationOptions& options = {});
  ~NavigationClient();

  // A path from start to goal on the head version, or the status saying why there is none.
  core::StatusOr<PlanResult> Plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal);
  // A path to the place labelled `label` nearest the start; kNotFound for an unknown label.
  core::StatusOr<PlanResult> PlanToLabel(const Eigen::Vector2d& start, const std::string& label);
  // Plan or PlanToLabel, as the goal says.
  core::StatusOr<PlanResult> PlanTo(const Eigen::Vector2d& start, const PlanGoal& goal);

  // The elevation and traversability of `region` (all when absent) at `version` (0: head).
  core::StatusOr<ElevationResult> GetElevationMap(const std::optional<Region>& region = {},
                                                  int64_t version = 0);

  // Streams map events with sequence > after_sequence (0: first a "current" event) to
  // `on_event` until it returns false, `canceller` cancels, or the stream fails. Returns
  // ok when the callback or the canceller ended it, else the stream's error.
  core::Status WatchMap(int64_t after_sequence,
                        const std::function<bool(const MapEvent&)>& on_event,
                        WatchCanceller* canceller = nullptr);

 private:
  core::StatusOr<PlanResult> CallPlan(const v1::PlanPathRequest& request);

  NavigationOptions options_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<MapStub> stub_;
};

// Keeps a goal and re-plans on every map event: what a controller runs on a thread of its
// own. Each plan (or planning error) goes to `on_plan` with the event that caused it.
class Replanner {
 public:
  using PlanCallback =
      std::function<void(const core::StatusOr<PlanResult>& plan, const MapEvent& trigger)>;

  Replanner(NavigationClient& client, const Eigen::Vector2d& start, PlanGoal goal,
            PlanCallback on_plan);

  // Plans on the current map, then again after every map event, until Stop(). A broken
  // stream (daemon restart) is re-opened after `reconnect_delay`, which plans again.
  // Returns ok after Stop(), or the error that made watching impossible (e.g. an unknown
  // goal label, which re-planning cannot fix).
  core::Status Run(std::chrono::milliseconds reconnect_delay = std::chrono::milliseconds(1000));

  // Ends Run() from any thread; a stopped Replanner does not run again.
  void Stop();

  // Called (before Run) with each transient watch failure Run retries after, e.g. UNAVAILABLE.
  void OnWatchError(std::function<void(const core::Status&)> callback);

  // Where the body is now: later plans start here. Thread-safe.
  void SetStart(const Eigen::Vector2d& start);

 private:
  Eigen::Vector2d start() const;
  // Plans from the current start; returns false when the error is permanent.
  bool PlanFor(const MapEvent& trigger, core::Status* permanent_error);

  NavigationClient& client_;
  PlanGoal goal_;
  PlanCallback on_plan_;
  std::function<void(const core::Status&)> on_watch_error_;
  mutable std::mutex mutex_;
  Eigen::Vector2d start_;
  WatchCanceller canceller_;
  std::atomic<bool> stopped_{false};
};

}  // namespace exomap::client
