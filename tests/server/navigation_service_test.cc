// MapService.PlanPath, WatchMap and GetElevationMap through a real gRPC server on a
// loopback port, answering from a MapView filled by hand with a small synthetic floor,
// called through the controller library (client/navigation_client.h).

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <future>
#include <mutex>
#include <thread>

#include "client/navigation_client.h"
#include "core/planning/navigation_grid.h"
#include "core/planning/roadmap.h"
#include "server/map_view.h"
#include "server/services.h"
#include "tests/server/synthetic_floor.h"

namespace exomap::server {
namespace {

using client::NavigationClient;
using client::PlanResult;
using client::PlanStatus;
namespace terrain = core::terrain;
namespace planning = core::planning;

// Builds the roadmap once for all tests (OMPL's PRM takes a few seconds).
class NavigationServiceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto snapshot = testing::MakeFloorSnapshot(3);
    ASSERT_TRUE(snapshot.ok()) << snapshot.status().ToString();
    floor_ = new std::shared_ptr<const MapSnapshot>(*snapshot);
  }
  static void TearDownTestSuite() { delete floor_; }

  void SetUp() override {
    ASSERT_NE(floor_, nullptr);
    ctx_.map_view = &view_;
    // Plans here take milliseconds; the daemon's 2 s budget would only come into play on a
    // starved machine, and then cut the search or skip the shortcut and change the path.
    // The budget itself is tested with a spent one (SpentPlanningBudget...).
    ctx_.config.plan_timeout_seconds = 600;
    StartServer();
  }
  void TearDown() override { StopServer(); }

  void StartServer() {
    service_ = std::make_unique<MapServiceImpl>(ctx_);
    grpc::ServerBuilder builder;
    int port = 0;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
    builder.RegisterService(service_.get());
    server_ = builder.BuildAndStart();
    ASSERT_NE(port, 0);
    client_ = std::make_unique<NavigationClient>("127.0.0.1:" + std::to_string(port));
  }
  void StopServer() {
    ctx_.shutting_down = true;
    if (server_) server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
    server_.reset();
  }

  // Makes the synthetic floor current as `version`.
  void PublishFloor(int64_t version, std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> regions = {}) {
    auto snapshot = std::make_shared<MapSnapshot>(**floor_);
    snapshot->version = version;
    MapEvent event;
    event.version = version;
    event.kind = core::merge::MapEventKind::kMerged;
    event.session_id = "session-" + std::to_string(version);
    event.changed_regions = std::move(regions);
    view_.Publish(snapshot, event);
  }

  static std::shared_ptr<const MapSnapshot>* floor_;
  ServiceContext ctx_;
  MapView view_;
  std::unique_ptr<MapServiceImpl> service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<NavigationClient> client_;
};

std::shared_ptr<const MapSnapshot>* NavigationServiceTest::floor_ = nullptr;

// How long a test waits for the other thread before it fails instead of hanging; a guard
// against a lost event, never a bound on how fast anything is.
constexpr std::chrono::seconds kHangGuard(120);

// A thread that is stopped and joined on every way out of the test, a failed ASSERT's early
// return included (a std::thread still joinable when destroyed calls std::terminate).
// `stop` ends whatever the thread waits for; it is called before each join.
class ScopedThread {
 public:
  ScopedThread(std::function<void()> body, std::function<void()> stop)
      : stop_(std::move(stop)), thread_(std::move(body)) {}
  ~ScopedThread() { Join(); }
  ScopedThread(const ScopedThread&) = delete;
  ScopedThread& operator=(const ScopedThread&) = delete;

  void Join() {
    if (!thread_.joinable()) return;
    stop_();
    thread_.join();
  }

 private:
  std::function<void()> stop_;
  std::thread thread_;
};

// The y where the path crosses x = 5 (the wall with the door), or NaN.
double CrossingY(const PlanResult& plan) {
  for (size_t i = 1; i < plan.waypoints.size(); ++i) {
    const auto& a = plan.waypoints[i - 1];
    const auto& b = plan.waypoints[i];
    if ((a.x - 5) * (b.x - 5) <= 0 && a.x != b.x) return a.y + (b.y - a.y) * (5 - a.x) / (b.x - a.x);
  }
  return std::nan("");
}

TEST_F(NavigationServiceTest, PlansThroughTheDoorAndNamesTheRoomsPassed) {
  PublishFloor(3);
  auto plan = client_->Plan({1.0, 5.0}, {7.0, 4.0});
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  ASSERT_EQ(plan->status, PlanStatus::kOk) << plan->message;
  EXPECT_EQ(plan->version, 3);
  ASSERT_GE(plan->waypoints.size(), 3u);  // the straight line is blocked by the wall
  EXPECT_NEAR(plan->waypoints.front().y, 5.0, 1e-6);
  EXPECT_NEAR(plan->waypoints.back().y, 4.0, 1e-6);
  const double crossing = CrossingY(*plan);
  EXPECT_GT(crossing, 2.5);
  EXPECT_LT(crossing, 3.5);
  // Longer than the blocked straight line, shorter than a detour round the room.
  EXPECT_GT(plan->length, (Eigen::Vector2d(7, 4) - Eigen::Vector2d(1, 5)).norm() + 0.05);
  EXPECT_LT(plan->length, 8.0);
  EXPECT_NEAR(plan->waypoints.back().z, 0.07, 0.01);  // ground z = 0.01 x
  EXPECT_EQ(plan->places, (std::vector<std::string>{"office", "corridor", "meeting_room"}));
}

TEST_F(NavigationServiceTest, PlansToAPlaceLabel) {
  PublishFloor(3);
  auto plan = client_->PlanToLabel({1.0, 1.0}, "meeting_room");
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  ASSERT_EQ(plan->status, PlanStatus::kOk) << plan->message;
  EXPECT_LT((plan->goal - Eigen::Vector2d(7.0, 4.0)).norm(), 0.5);
  EXPECT_LT((Eigen::Vector2d(plan->waypoints.back().x, plan->waypoints.back().y) - plan->goal).norm(), 1e-6);
  ASSERT_FALSE(plan->places.empty());
  EXPECT_EQ(plan->places.back(), "meeting_room");
}

TEST_F(NavigationServiceTest, UnknownLabelIsNotFoundAndListsTheKnownLabels) {
  PublishFloor(3);
  auto plan = client_->PlanToLabel({1.0, 1.0}, "kitchen");
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().code(), core::StatusCode::kNotFound);
  EXPECT_NE(plan.status().message().find("kitchen"), std::string::npos);
  EXPECT_NE(plan.status().message().find("meeting_room"), std::string::npos);
}

TEST_F(NavigationServiceTest, StartOrGoalOnTheWallIsNotTraversable) {
  PublishFloor(3);
  auto start = client_->Plan({5.0, 1.0}, {7.0, 4.0});
  ASSERT_TRUE(start.ok()) << start.status().ToString();
  EXPECT_EQ(start->status, PlanStatus::kStartNotTraversable);
  EXPECT_TRUE(start->waypoints.empty());
  auto goal = client_->Plan({1.0, 1.0}, {5.0, 1.0});
  ASSERT_TRUE(goal.ok()) << goal.status().ToString();
  EXPECT_EQ(goal->status, PlanStatus::kGoalNotTraversable);
  auto unknown = client_->Plan({1.0, 1.0}, {2.0, 5.8});  // unobserved ground
  ASSERT_TRUE(unknown.ok());
  EXPECT_EQ(unknown->status, PlanStatus::kGoalNotTraversable);
}

TEST_F(NavigationServiceTest, ClosedOffRoomIsDisconnected) {
  PublishFloor(3);
  auto plan = client_->Plan({1.0, 1.0}, {9.3, 3.0});
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  EXPECT_EQ(plan->status, PlanStatus::kDisconnected) << plan->message;
  EXPECT_EQ(plan->version, 3);
}

TEST_F(NavigationServiceTest, NonFiniteCoordinatesAreInvalidArguments) {
  PublishFloor(3);
  auto plan = client_->Plan({std::nan(""), 1.0}, {7.0, 4.0});
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().code(), core::StatusCode::kInvalidArgument);
  auto goal = client_->Plan({1.0, 1.0}, {7.0, INFINITY});
  ASSERT_FALSE(goal.ok());
  EXPECT_EQ(goal.status().code(), core::StatusCode::kInvalidArgument);
  auto label = client_->PlanToLabel({1.0, 1.0}, "");
  ASSERT_FALSE(label.ok());
  EXPECT_EQ(label.status().code(), core::StatusCode::kInvalidArgument);
}

TEST_F(NavigationServiceTest, EmptyMapIsAFailedPrecondition) {
  auto plan = client_->Plan({1.0, 1.0}, {7.0, 4.0});
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().code(), core::StatusCode::kFailedPrecondition);
}

TEST_F(NavigationServiceTest, VersionWithoutRoadmapAnswersNoMap) {
  auto snapshot = std::make_shared<MapSnapshot>();
  snapshot->version = 2;
  view_.Publish(snapshot, MapEvent{0, 2, core::merge::MapEventKind::kMerged, "s", {}});
  auto plan = client_->Plan({1.0, 1.0}, {7.0, 4.0});
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  EXPECT_EQ(plan->status, PlanStatus::kNoMap);
  EXPECT_EQ(plan->version, 2);
}

TEST_F(NavigationServiceTest, SpentPlanningBudgetIsReportedAsDeadlineExceeded) {
  ctx_.config.plan_timeout_seconds = 1e-9;  // the search stops at its first deadline check
  PublishFloor(3);
  auto plan = client_->Plan({1.0, 5.0}, {7.0, 4.0});
  ASSERT_TRUE(plan.ok()) << plan.status().ToString();
  EXPECT_EQ(plan->status, PlanStatus::kDeadlineExceeded) << plan->message;
  EXPECT_TRUE(plan->waypoints.empty());
}

TEST_F(NavigationServiceTest, WatchStartsWithTheCurrentVersionThenStreamsEvents) {
  PublishFloor(3);
  // Once the watcher holds the stream's first ("current") event the server watches from its
  // sequence on, so the version published after that is the stream's next event.
  std::promise<void> first_event;
  std::promise<std::vector<client::MapEvent>> got;
  client::WatchCanceller canceller;
  ScopedThread watcher(
      [&] {
        std::vector<client::MapEvent> events;
        core::Status s = client_->WatchMap(
            0,
            [&](const client::MapEvent& e) {
              events.push_back(e);
              if (events.size() == 1) first_event.set_value();
              return events.size() < 2;
            },
            &canceller);
        EXPECT_TRUE(s.ok()) << s.ToString();
        if (events.empty()) first_event.set_value();  // the assertions below say what is missing
        got.set_value(events);
      },
      [&] { canceller.Cancel(); });
  ASSERT_EQ(first_event.get_future().wait_for(kHangGuard), std::future_status::ready);
  PublishFloor(4, {{{1, 2}, {3, 4}}});
  auto future = got.get_future();
  ASSERT_EQ(future.wait_for(kHangGuard), std::future_status::ready);
  watcher.Join();
  const auto events = future.get();
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].kind, core::merge::MapEventKind::kCurrent);
  EXPECT_EQ(events[0].version, 3);
  EXPECT_EQ(events[1].kind, core::merge::MapEventKind::kMerged);
  EXPECT_EQ(events[1].version, 4);
  EXPECT_EQ(events[1].sequence, events[0].sequence + 1);
  EXPECT_EQ(events[1].session_id, "session-4");
  ASSERT_EQ(events[1].changed_regions.size(), 1u);
  EXPECT_EQ(events[1].changed_regions[0].second, Eigen::Vector2d(3, 4));
}

TEST_F(NavigationServiceTest, WatchFromASequenceReplaysTheKeptEventsAfterIt) {
  PublishFloor(3);
  PublishFloor(4);
  PublishFloor(5);
  std::vector<int64_t> versions;
  core::Status s = client_->WatchMap(1, [&](const client::MapEvent& e) {
    versions.push_back(e.version);
    return versions.size() < 2;
  });
  EXPECT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(versions, (std::vector<int64_t>{4, 5}));
}

TEST_F(NavigationServiceTest, ReplannerPlansAgainWhenTheMapChanges) {
  PublishFloor(3);
  std::mutex mutex;
  std::condition_variable planned;
  std::vector<int64_t> plan_versions;
  client::Replanner replanner(*client_, {1.0, 1.0}, client::PlanGoal::Label("meeting_room"),
                              [&](const core::StatusOr<PlanResult>& plan, const client::MapEvent&) {
                                std::lock_guard<std::mutex> lock(mutex);
                                plan_versions.push_back(plan.ok() && plan->ok() ? plan->version : -1);
                                planned.notify_all();
                              });
  auto wait_for_plans = [&](size_t count) {
    std::unique_lock<std::mutex> lock(mutex);
    return planned.wait_for(lock, kHangGuard, [&] { return plan_versions.size() >= count; });
  };
  ScopedThread runner([&] { EXPECT_TRUE(replanner.Run().ok()); }, [&] { replanner.Stop(); });
  // The first plan answers the stream's "current" event: the watch is open from there on.
  ASSERT_TRUE(wait_for_plans(1)) << "no first plan";
  PublishFloor(4);
  ASSERT_TRUE(wait_for_plans(2)) << "no plan after the map changed";
  runner.Join();
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(plan_versions, (std::vector<int64_t>{3, 4}));
}

TEST_F(NavigationServiceTest, ReplannerGivesUpOnAnUnknownLabel) {
  PublishFloor(3);
  int calls = 0;
  client::Replanner replanner(*client_, {1.0, 1.0}, client::PlanGoal::Label("kitchen"),
                              [&](const core::StatusOr<PlanResult>&, const client::MapEvent&) { ++calls; });
  core::Status ended = replanner.Run();
  EXPECT_EQ(ended.code(), core::StatusCode::kNotFound);
  EXPECT_EQ(calls, 1);
}

TEST_F(NavigationServiceTest, ElevationRegionHoldsTheCellsOfThatBox) {
  PublishFloor(3);
  auto region = client_->GetElevationMap(client::Region{{1.0, 2.0}, {2.0, 2.5}});
  ASSERT_TRUE(region.ok()) << region.status().ToString();
  EXPECT_EQ(region->version, 3);
  const terrain::ElevationMap& map = region->map;
  EXPECT_NEAR(map.grid.origin.x(), 1.0, 1e-9);
  EXPECT_NEAR(map.grid.origin.y(), 2.0, 1e-9);
  EXPECT_EQ(map.grid.width, 21);   // cells touching [1, 2] in x, both ends included
  EXPECT_EQ(map.grid.height, 11);
  const terrain::ElevationMap& source = *(*floor_)->elevation;
  for (int row = 0; row < map.grid.height; ++row) {
    for (int col = 0; col < map.grid.width; ++col) {
      const Eigen::Vector2d c = map.grid.CenterOf(col, row);
      const Eigen::Vector2i s = source.grid.CellOf(c.x(), c.y());
      ASSERT_EQ(map.elevation[map.grid.Index(col, row)], source.elevation[source.grid.Index(s.x(), s.y())]);
    }
  }
  auto whole = client_->GetElevationMap();
  ASSERT_TRUE(whole.ok()) << whole.status().ToString();
  EXPECT_EQ(whole->map.grid, source.grid);
  // Unknown cells stay NaN on the wire.
  EXPECT_TRUE(std::isnan(whole->map.traversability.back()));
}

TEST_F(NavigationServiceTest, ElevationRequestErrorsSayWhatToDo) {
  PublishFloor(3);
  auto outside = client_->GetElevationMap(client::Region{{20, 20}, {21, 21}});
  ASSERT_FALSE(outside.ok());
  EXPECT_EQ(outside.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(outside.status().message().find("covers"), std::string::npos);
  auto inverted = client_->GetElevationMap(client::Region{{2, 2}, {1, 1}});
  ASSERT_FALSE(inverted.ok());
  EXPECT_EQ(inverted.status().code(), core::StatusCode::kInvalidArgument);
  ctx_.config.max_message_bytes = 64 << 10;  // room for ~8k cells, the floor has 24k
  auto big = client_->GetElevationMap();
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.status().code(), core::StatusCode::kResourceExhausted);
  EXPECT_NE(big.status().message().find("smaller region"), std::string::npos);
  auto small = client_->GetElevationMap(client::Region{{0, 0}, {2, 2}});
  EXPECT_TRUE(small.ok()) << small.status().ToString();
}

TEST_F(NavigationServiceTest, ElevationOfAnEmptyMapIsAFailedPrecondition) {
  auto map = client_->GetElevationMap();
  ASSERT_FALSE(map.ok());
  EXPECT_EQ(map.status().code(), core::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace exomap::server
