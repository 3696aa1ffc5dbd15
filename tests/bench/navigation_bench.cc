// What the gRPC layer adds to a plan: Roadmap::Plan called in-process (the baseline) versus
// PlanPath through a loopback gRPC server and the controller library, on the same
// synthetic floor and query (through the door). Also the whole-floor GetElevationMap.

#include <benchmark/benchmark.h>
#include <grpcpp/grpcpp.h>

#include <chrono>

#include "client/navigation_client.h"
#include "server/services.h"
#include "tests/server/synthetic_floor.h"

namespace exomap::server {
namespace {

const Eigen::Vector2d kStart(1.0, 5.0), kGoal(7.0, 4.0);

std::shared_ptr<const MapSnapshot> Floor() {
  static std::shared_ptr<const MapSnapshot> floor = *testing::MakeFloorSnapshot(1);
  return floor;
}

// A loopback server answering from the floor snapshot.
struct LoopbackServer {
  ServiceContext ctx;
  MapView view;
  std::unique_ptr<MapServiceImpl> service;
  std::unique_ptr<grpc::Server> server;
  std::unique_ptr<client::NavigationClient> client;

  LoopbackServer() {
    ctx.map_view = &view;
    view.Publish(Floor(), MapEvent{0, 1, core::merge::MapEventKind::kMerged, "", {}});
    service = std::make_unique<MapServiceImpl>(ctx);
    grpc::ServerBuilder builder;
    int port = 0;
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
    builder.RegisterService(service.get());
    server = builder.BuildAndStart();
    client = std::make_unique<client::NavigationClient>("127.0.0.1:" + std::to_string(port));
  }
  ~LoopbackServer() { server->Shutdown(); }
};

void BM_RoadmapPlanInProcess(benchmark::State& state) {
  const auto floor = Floor();
  for (auto _ : state) {
    auto path = floor->roadmap->Plan(kStart, kGoal,
                                     std::chrono::steady_clock::now() + std::chrono::seconds(2));
    if (path.status != core::planning::PlanStatus::kOk) state.SkipWithError("no path");
    benchmark::DoNotOptimize(path);
  }
}
BENCHMARK(BM_RoadmapPlanInProcess)->Unit(benchmark::kMicrosecond);

void BM_PlanPathOverLoopbackGrpc(benchmark::State& state) {
  LoopbackServer loopback;
  for (auto _ : state) {
    auto plan = loopback.client->Plan(kStart, kGoal);
    if (!plan.ok() || !plan->ok()) state.SkipWithError("no path");
    benchmark::DoNotOptimize(plan);
  }
}
BENCHMARK(BM_PlanPathOverLoopbackGrpc)->Unit(benchmark::kMicrosecond);

void BM_GetElevationMapWholeFloor(benchmark::State& state) {
  LoopbackServer loopback;
  for (auto _ : state) {
    auto map = loopback.client->GetElevationMap();
    if (!map.ok()) state.SkipWithError("no map");
    benchmark::DoNotOptimize(map);
  }
  state.counters["cells"] = static_cast<double>(Floor()->elevation->grid.cell_count());
}
BENCHMARK(BM_GetElevationMapWholeFloor)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace exomap::server

BENCHMARK_MAIN();
