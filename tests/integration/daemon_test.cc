// End to end against a real exomapd on a loopback port: the CLI uploads, lists, shows and
// deletes; the daemon restarts and still has the data; generic gRPC health and reflection
// answer.

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <google/protobuf/descriptor.pb.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <nlohmann/json.hpp>

#include "client/exomap_client.h"
#include "client/navigation_client.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpc/reflection/v1/reflection.grpc.pb.h"
#include "grpc/reflection/v1alpha/reflection.grpc.pb.h"
#include "tests/integration/daemon_process.h"

namespace exomap::testing {
namespace {

using ::testing::HasSubstr;

class DaemonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    store_ = dir_.path() / "store" / "exomap.db";
    bundle_ = dir_.path() / "walk";
    CommandResult gen = RunBinary("exomap", {"bundle", "generate", bundle_.string(),
                                             "--keyframes", "4", "--seed", "7"});
    ASSERT_EQ(gen.exit_code, 0) << gen.err;
    ASSERT_TRUE(daemon_.Start(store_)) << daemon_.error();
  }

  CommandResult Cli(std::vector<std::string> args) {
    args.insert(args.begin(), {"--server", daemon_.address()});
    return RunBinary("exomap", args);
  }

  std::vector<std::string> ListedIds() {
    CommandResult list = Cli({"sessions", "list", "--json"});
    EXPECT_EQ(list.exit_code, 0) << list.err;
    std::vector<std::string> ids;
    const nlohmann::json listed = nlohmann::json::parse(list.out);
    for (const auto& s : listed["sessions"]) ids.push_back(s["id"]);
    return ids;
  }

  std::string UploadedId() {
    CommandResult up = Cli({"upload", bundle_.string(), "--json"});
    EXPECT_EQ(up.exit_code, 0) << up.err;
    return nlohmann::json::parse(up.out)["session"]["id"];
  }

  TempDir dir_;
  std::filesystem::path store_, bundle_;
  DaemonProcess daemon_;
};

TEST_F(DaemonTest, UploadedSessionIsListedAndSurvivesRestart) {
  const std::string id = UploadedId();
  EXPECT_THAT(ListedIds(), ::testing::ElementsAre(id));

  EXPECT_EQ(daemon_.Stop(SIGTERM), 0) << "exomapd should exit cleanly on SIGTERM";
  ASSERT_TRUE(daemon_.Start(store_)) << daemon_.error();
  EXPECT_THAT(ListedIds(), ::testing::ElementsAre(id));

  CommandResult show = Cli({"sessions", "show", id, "--json", "--graph"});
  ASSERT_EQ(show.exit_code, 0) << show.err;
  nlohmann::json j = nlohmann::json::parse(show.out);
  EXPECT_EQ(j["session"]["keyframe_count"], 4);
  EXPECT_EQ(j["graph"]["vertices"].size(), 4u);
}

TEST_F(DaemonTest, FirstSessionMergesAsTheMapFrameAndExportsItsPoses) {
  CommandResult up = Cli({"upload", bundle_.string(), "--wait", "--json"});
  ASSERT_EQ(up.exit_code, 0) << up.err;
  nlohmann::json merge = nlohmann::json::parse(up.out);
  EXPECT_EQ(merge["state"], "merged");
  EXPECT_EQ(merge["map_version"], 1);

  // The first session defines the map frame: its optimised poses are its own.
  const std::string id = merge["session_id"];
  const auto poses_file = dir_.path() / "poses.txt";
  CommandResult exported = Cli({"export", "poses", "--session", id, poses_file.string()});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  CommandResult show = Cli({"sessions", "show", id, "--json", "--graph"});
  nlohmann::json graph = nlohmann::json::parse(show.out)["graph"];
  std::ifstream in(poses_file);
  std::string line;
  std::getline(in, line);  // header
  size_t rows = 0;
  double t, x, y, z;
  while (in >> t >> x >> y >> z && std::getline(in, line)) {
    const auto& expected = graph["vertices"][rows]["t_m_b"]["translation"];
    EXPECT_NEAR(x, expected[0].get<double>(), 1e-9);
    EXPECT_NEAR(y, expected[1].get<double>(), 1e-9);
    EXPECT_NEAR(z, expected[2].get<double>(), 1e-9);
    ++rows;
  }
  EXPECT_EQ(rows, 4u);

  // After a restart the merge is not redone and the state is kept.
  EXPECT_EQ(daemon_.Stop(SIGTERM), 0);
  ASSERT_TRUE(daemon_.Start(store_)) << daemon_.error();
  CommandResult again = Cli({"sessions", "show", id, "--json"});
  EXPECT_EQ(nlohmann::json::parse(again.out)["session"]["state"], "merged");
}

TEST_F(DaemonTest, SessionOfAnotherBuildingEndsDisconnectedWithAReason) {
  ASSERT_EQ(Cli({"upload", bundle_.string(), "--wait"}).exit_code, 0);
  const auto other = dir_.path() / "other";
  ASSERT_EQ(RunBinary("exomap", {"bundle", "generate", other.string(), "--keyframes", "4",
                                 "--seed", "8"}).exit_code, 0);
  CommandResult up = Cli({"upload", other.string(), "--wait", "--json"});
  ASSERT_EQ(up.exit_code, 0) << up.err;
  nlohmann::json merge = nlohmann::json::parse(up.out);
  EXPECT_EQ(merge["state"], "disconnected");
  EXPECT_THAT(merge["reason"].get<std::string>(), HasSubstr("no keyframe registered"));
  CommandResult missing = Cli({"export", "poses", "--session", "00000000-0000-4000-8000-000000000000",
                               (dir_.path() / "x.txt").string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.err, HasSubstr("not found"));
}

TEST_F(DaemonTest, RetriedUploadIsIdempotentAndChangedContentIsRefused) {
  const std::string id = UploadedId();
  CommandResult again = Cli({"upload", bundle_.string(), "--json"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(nlohmann::json::parse(again.out)["already_stored"].get<bool>());

  // Same id, different content: rename the session in session.yaml.
  const std::filesystem::path yaml = bundle_ / "session.yaml";
  std::ifstream in(yaml);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const std::string renamed =
      std::regex_replace(text, std::regex("(^|\n)name:[^\n]*"), "$1name: changed walk");
  ASSERT_NE(renamed, text);
  text = renamed;
  std::ofstream(yaml) << text;
  CommandResult conflict = Cli({"upload", bundle_.string()});
  EXPECT_EQ(conflict.exit_code, 1);
  EXPECT_THAT(conflict.err, HasSubstr("already exists"));
  EXPECT_THAT(ListedIds(), ::testing::ElementsAre(id));
}

TEST_F(DaemonTest, DeletingAMergedSessionIsRefusedAndUnknownIdsAreNotFound) {
  CommandResult up = Cli({"upload", bundle_.string(), "--wait", "--json"});
  ASSERT_EQ(up.exit_code, 0) << up.err;
  const std::string id = nlohmann::json::parse(up.out)["session_id"];
  CommandResult del = Cli({"sessions", "delete", id});
  EXPECT_EQ(del.exit_code, 1);
  EXPECT_THAT(del.err, HasSubstr("failed precondition"));
  EXPECT_THAT(del.err, HasSubstr("map version"));
  EXPECT_THAT(ListedIds(), ::testing::ElementsAre(id)) << "a refused delete must keep the session";

  const std::string unknown = "00000000-0000-4000-8000-00000000abcd";
  for (const char* verb : {"show", "delete"}) {
    CommandResult missing = Cli({"sessions", verb, unknown});
    EXPECT_EQ(missing.exit_code, 1) << verb;
    EXPECT_THAT(missing.err, HasSubstr("not found")) << verb;
    EXPECT_THAT(missing.err, HasSubstr(unknown)) << verb;
  }
}

// One exomapd per store: a second refuses at start naming the store, and a SIGKILLed one
// leaves no lock behind (flock dies with its process).
TEST_F(DaemonTest, ASecondDaemonOnTheSameStoreRefusesAndAKilledOneBlocksNothing) {
  const std::string id = UploadedId();
  CommandResult second = RunBinary("exomapd", {"--store", store_.string(), "--listen",
                                               "127.0.0.1:0"});
  EXPECT_EQ(second.exit_code, 1) << second.err;
  EXPECT_THAT(second.err, HasSubstr("store " + store_.string() +
                                    " is in use by another exomapd (pid "));
  EXPECT_TRUE(std::regex_search(second.err, std::regex(R"(\(pid [0-9]+;)"))) << second.err;
  EXPECT_THAT(ListedIds(), ::testing::ElementsAre(id)) << "the first keeps serving";

  EXPECT_EQ(daemon_.Stop(SIGKILL), -SIGKILL);
  EXPECT_TRUE(std::filesystem::exists(store_.string() + ".lock"));
  ASSERT_TRUE(daemon_.Start(store_)) << "a killed daemon's lock blocked the restart: "
                                     << daemon_.error();
  EXPECT_THAT(ListedIds(), ::testing::ElementsAre(id));
}

TEST_F(DaemonTest, PlainGrpcHealthCheckAnswersServing) {
  client::ExomapClient client(daemon_.address());
  auto serving = client.IsServing();
  ASSERT_TRUE(serving.ok()) << serving.status().ToString();
  EXPECT_TRUE(*serving);
  CommandResult health = Cli({"health"});
  EXPECT_EQ(health.exit_code, 0);
  EXPECT_THAT(health.out, HasSubstr("SERVING"));
}

TEST_F(DaemonTest, ReflectionListsTheServices) {
  auto channel = grpc::CreateChannel(daemon_.address(), grpc::InsecureChannelCredentials());
  auto stub = grpc::reflection::v1alpha::ServerReflection::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  auto stream = stub->ServerReflectionInfo(&context);
  grpc::reflection::v1alpha::ServerReflectionRequest request;
  request.set_list_services("");
  ASSERT_TRUE(stream->Write(request));
  stream->WritesDone();
  grpc::reflection::v1alpha::ServerReflectionResponse response;
  ASSERT_TRUE(stream->Read(&response));
  std::vector<std::string> names;
  for (const auto& s : response.list_services_response().service()) names.push_back(s.name());
  EXPECT_THAT(names, ::testing::IsSupersetOf({"exomap.v1.SessionService", "exomap.v1.AdminService",
                                              "grpc.health.v1.Health"}));
  EXPECT_TRUE(stream->Finish().ok());
}

// Reflection v1, which newer tools ask for first, answers as v1alpha does: the services,
// and the descriptor of a file by a symbol in it.
TEST_F(DaemonTest, ReflectionV1ListsTheServicesAndDescribesThem) {
  namespace v1 = grpc::reflection::v1;
  auto channel = grpc::CreateChannel(daemon_.address(), grpc::InsecureChannelCredentials());
  auto stub = v1::ServerReflection::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  auto stream = stub->ServerReflectionInfo(&context);
  v1::ServerReflectionRequest list;
  list.set_list_services("");
  ASSERT_TRUE(stream->Write(list));
  v1::ServerReflectionResponse listed;
  ASSERT_TRUE(stream->Read(&listed));
  std::vector<std::string> names;
  for (const auto& s : listed.list_services_response().service()) names.push_back(s.name());
  EXPECT_THAT(names, ::testing::IsSupersetOf({"exomap.v1.MapService", "grpc.health.v1.Health",
                                              "grpc.reflection.v1.ServerReflection"}));
  v1::ServerReflectionRequest symbol;
  symbol.set_file_containing_symbol("exomap.v1.MapService");
  ASSERT_TRUE(stream->Write(symbol));
  v1::ServerReflectionResponse described;
  ASSERT_TRUE(stream->Read(&described));
  ASSERT_GT(described.file_descriptor_response().file_descriptor_proto_size(), 0);
  google::protobuf::FileDescriptorProto file;
  ASSERT_TRUE(file.ParseFromString(described.file_descriptor_response().file_descriptor_proto(0)));
  EXPECT_EQ(file.package(), "exomap.v1");
  EXPECT_EQ(described.original_request().file_containing_symbol(), "exomap.v1.MapService");
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

// Probes may ask for one service by name; reflection describes the health service too.
TEST_F(DaemonTest, HealthAnswersPerServiceAndReflectionDescribesIt) {
  auto channel = grpc::CreateChannel(daemon_.address(), grpc::InsecureChannelCredentials());
  auto health = grpc::health::v1::Health::NewStub(channel);
  for (const std::string service :
       {"", "exomap.v1.SessionService", "exomap.v1.AdminService", "exomap.v1.MapService"}) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    grpc::health::v1::HealthCheckRequest request;
    request.set_service(service);
    grpc::health::v1::HealthCheckResponse response;
    ASSERT_TRUE(health->Check(&context, request, &response).ok()) << service;
    EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING) << service;
  }
  {
    grpc::ClientContext context;
    grpc::health::v1::HealthCheckRequest request;
    request.set_service("exomap.v1.NoSuchService");
    grpc::health::v1::HealthCheckResponse response;
    EXPECT_EQ(health->Check(&context, request, &response).error_code(),
              grpc::StatusCode::NOT_FOUND);
  }
  auto reflection = grpc::reflection::v1::ServerReflection::NewStub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  auto stream = reflection->ServerReflectionInfo(&context);
  grpc::reflection::v1::ServerReflectionRequest symbol;
  symbol.set_file_containing_symbol("grpc.health.v1.Health");
  ASSERT_TRUE(stream->Write(symbol));
  grpc::reflection::v1::ServerReflectionResponse described;
  ASSERT_TRUE(stream->Read(&described));
  ASSERT_GT(described.file_descriptor_response().file_descriptor_proto_size(), 0)
      << described.error_response().error_message();
  google::protobuf::FileDescriptorProto file;
  ASSERT_TRUE(file.ParseFromString(described.file_descriptor_response().file_descriptor_proto(0)));
  EXPECT_EQ(file.package(), "grpc.health.v1");
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
}

// GetElevationMap turns any region into cells without overflow: one of ±1e9 m (2e10 cells,
// more than an int holds) is the whole map, one beside the map overlaps nothing, and NaN or
// infinite corners are refused.
TEST_F(DaemonTest, ElevationRegionsOfAnySizeAreClampedToTheMap) {
  ASSERT_EQ(Cli({"upload", bundle_.string(), "--wait"}).exit_code, 0);
  client::ExomapClient exomap(daemon_.address());
  client::NavigationClient navigation(exomap.channel());
  auto whole = navigation.GetElevationMap();
  ASSERT_TRUE(whole.ok()) << whole.status().ToString();
  ASSERT_GT(whole->map.grid.cell_count(), 0);

  auto huge = navigation.GetElevationMap(client::Region{{-1e9, -1e9}, {1e9, 1e9}});
  ASSERT_TRUE(huge.ok()) << huge.status().ToString();
  EXPECT_EQ(huge->map.grid, whole->map.grid);

  auto beside = navigation.GetElevationMap(client::Region{{1e9, 1e9}, {2e9, 2e9}});
  ASSERT_FALSE(beside.ok());
  EXPECT_EQ(beside.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_THAT(beside.status().message(), HasSubstr("does not overlap the elevation map"));

  const double inf = std::numeric_limits<double>::infinity();
  for (const client::Region& bad : {client::Region{{std::nan(""), 0}, {1, 1}},
                                    client::Region{{-inf, -inf}, {inf, inf}}}) {
    auto refused = navigation.GetElevationMap(bad);
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.status().code(), core::StatusCode::kInvalidArgument);
    EXPECT_THAT(refused.status().message(), HasSubstr("region corners must be finite numbers"));
  }
}

TEST_F(DaemonTest, CliReportsAnUnreachableServer) {
  CommandResult result = RunBinary("exomap", {"--server", "127.0.0.1:1", "sessions", "list"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr("unavailable"));
}

}  // namespace
}  // namespace exomap::testing
