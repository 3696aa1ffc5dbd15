#include "client/navigation_client.h"

#include <thread>

#include "api/event_convert.h"
#include "api/grpc_status.h"
#include "api/navigation_convert.h"
#include "client/exomap_client.h"
#include "client/stubs.h"

namespace exomap::client {
namespace {

// Errors that re-planning on a later map cannot fix.
bool IsPermanent(const core::Status& status) {
  return status.code() == core::StatusCode::kInvalidArgument ||
         status.code() == core::StatusCode::kNotFound ||
         status.code() == core::StatusCode::kInternal;
}

}  // namespace

void WatchCanceller::Cancel() {
  std::lock_guard<std::mutex> lock(mutex_);
  cancelled_ = true;
  if (context_) context_->TryCancel();
}

void WatchCanceller::Attach(grpc::ClientContext* context) {
  std::lock_guard<std::mutex> lock(mutex_);
  context_ = context;
  if (cancelled_) context_->TryCancel();
}

void WatchCanceller::Detach() {
  std::lock_guard<std::mutex> lock(mutex_);
  context_ = nullptr;
}

NavigationClient::NavigationClient(const std::string& address, const NavigationOptions& options)
    : NavigationClient(Connection::To(address), options) {}

NavigationClient::NavigationClient(const Connection& connection, const NavigationOptions& options)
    : NavigationClient(MakeChannel(connection, options.max_message_bytes), options) {}

NavigationClient::NavigationClient(std::shared_ptr<grpc::Channel> channel,
                                   const NavigationOptions& options)
    : options_(options), channel_(std::move(channel)), stub_(std::make_unique<MapStub>(channel_)) {}

NavigationClient::~NavigationClient() = default;

core::StatusOr<PlanResult> NavigationClient::CallPlan(const v1::PlanPathRequest& request) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + options_.plan_timeout);
  v1::PlanPathResponse response;
  grpc::Status status = stub_->rpc->PlanPath(&context, request, &response);
  if (!status.ok()) return api::FromGrpcStatus(status);
  return api::FromProto(response);
}

core::StatusOr<PlanResult> NavigationClient::Plan(const Eigen::Vector2d& start,
                                                  const Eigen::Vector2d& goal) {
  v1::PlanPathRequest request;
  *request.mutable_start() = api::ToPointProto(start);
  *request.mutable_goal_point() = api::ToPointProto(goal);
  return CallPlan(request);
}

core::StatusOr<PlanResult> NavigationClient::PlanToLabel(const Eigen::Vector2d& start,
                                                         const std::string& label) {
  v1::PlanPathRequest request;
  *request.mutable_start() = api::ToPointProto(start);
  request.set_goal_label(label);
  return CallPlan(request);
}

core::StatusOr<PlanResult> NavigationClient::PlanTo(const Eigen::Vector2d& start,
                                                    const PlanGoal& goal) {
  return goal.point ? Plan(start, *goal.point) : PlanToLabel(start, goal.label);
}

core::StatusOr<ElevationResult> NavigationClient::GetElevationMap(
    const std::optional<Region>& region, int64_t version) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + options_.call_timeout);
  v1::GetElevationMapRequest request;
  if (region) *request.mutable_region() = api::ToRegionProto(region->first, region->second);
  request.set_version(version);
  v1::GetElevationMapResponse response;
  grpc::Status status = stub_->rpc->GetElevationMap(&context, request, &response);
  if (!status.ok()) return api::FromGrpcStatus(status);
  core::StatusOr<core::terrain::ElevationMap> map = api::FromProto(response);
  if (!map.ok()) return map.status();
  return ElevationResult{response.version(), std::move(map).value()};
}

core::Status NavigationClient::WatchMap(int64_t after_sequence,
                                        const std::function<bool(const MapEvent&)>& on_event,
                                        WatchCanceller* canceller) {
  grpc::ClientContext context;
  if (canceller) canceller->Attach(&context);
  v1::WatchMapRequest request;
  request.set_after_sequence(after_sequence);
  auto reader = stub_->rpc->WatchMap(&context, request);
  v1::MapEvent message;
  bool stopped_by_callback = false;
  while (reader->Read(&message)) {
    if (!on_event(api::FromProto(message))) {
      stopped_by_callback = true;
      context.TryCancel();
      break;
    }
  }
  grpc::Status status = reader->Finish();
  const bool cancelled = canceller && canceller->cancelled();
  if (canceller) canceller->Detach();
  if (stopped_by_callback || cancelled) return core::Status::Ok();
  if (status.ok()) return core::Status(core::StatusCode::kUnavailable, "the map watch ended");
  return api::FromGrpcStatus(status);
}

Replanner::Replanner(NavigationClient& client, const Eigen::Vector2d& start, PlanGoal goal,
                     PlanCallback on_plan)
    : client_(client), goal_(std::move(goal)), on_plan_(std::move(on_plan)), start_(start) {}

Eigen::Vector2d Replanner::start() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return start_;
}

void Replanner::SetStart(const Eigen::Vector2d& start) {
  std::lock_guard<std::mutex> lock(mutex_);
  start_ = start;
}

void Replanner::OnWatchError(std::function<void(const core::Status&)> callback) {
  on_watch_error_ = std::move(callback);
}

void Replanner::Stop() {
  stopped_ = true;
  canceller_.Cancel();
}

bool Replanner::PlanFor(const MapEvent& trigger, core::Status* permanent_error) {
  core::StatusOr<PlanResult> plan = client_.PlanTo(start(), goal_);
  on_plan_(plan, trigger);
  if (!plan.ok() && IsPermanent(plan.status())) {
    *permanent_error = plan.status();
    return false;
  }
  return true;
}

core::Status Replanner::Run(std::chrono::milliseconds reconnect_delay) {
  core::Status permanent;
  while (!stopped_) {
    // From 0 the stream opens with a "current" event: the first plan of each connection.
    core::Status watch = client_.WatchMap(
        0,
        [&](const MapEvent& event) { return !stopped_ && PlanFor(event, &permanent); },
        &canceller_);
    if (!permanent.ok()) return permanent;
    if (stopped_) return core::Status::Ok();
    if (IsPermanent(watch)) return watch;
    if (on_watch_error_) on_watch_error_(watch);
    std::this_thread::sleep_for(reconnect_delay);
  }
  return core::Status::Ok();
}

}  // namespace exomap::client
