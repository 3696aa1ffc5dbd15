// Sessions as an in-process exomapd (ExomapServer) keeps them, seen through the client
// library: one session per UUID whatever its letter case, merges cut off by a crash
// recovered at the next start, and one daemon per store file (issue 15).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "client/bundle/synthetic_bundle.h"
#include "client/exomap_client.h"
#include "server/server.h"
#include "storage/session_digest.h"
#include "storage/sqlite_store.h"

namespace exomap::server {
namespace {

using core::SessionState;

class TempDir {
 public:
  TempDir() {
    std::random_device random;
    path_ = std::filesystem::temp_directory_path() /
            ("exomap-session-service-" + std::to_string(random()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::filesystem::path File(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

core::Session Synthetic(uint32_t seed, const std::string& id = "") {
  client::SyntheticSessionOptions options;
  options.seed = seed;
  options.keyframes = 4;
  options.id = id;
  return client::MakeSyntheticSession(options);
}

std::string Upper(std::string text) {
  for (char& c : text) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return text;
}

class SessionServiceTest : public ::testing::Test {
 protected:
  ServerConfig Config() const {
    ServerConfig config;
    config.store_path = dir_.File("exomap.db").string();
    config.listen = "127.0.0.1:0";
    config.workers = 1;
    config.shutdown_grace_seconds = 1;
    return config;
  }

  void StartServer() {
    auto started = ExomapServer::Start(Config());
    ASSERT_TRUE(started.ok()) << started.status().ToString();
    server_ = std::move(started).value();
    client_ = std::make_unique<client::ExomapClient>(server_->address());
  }

  void StopServer() {
    client_.reset();
    server_.reset();
  }

  // The store as a killed daemon would have left it: opened, edited by `edit`, closed.
  void EditStore(const std::function<void(storage::SqliteStore&)>& edit) const {
    auto store = storage::SqliteStore::Open(dir_.File("exomap.db"));
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    edit(**store);
  }

  // A stored session left in state merging, as by a daemon killed mid-merge `earlier` times
  // in a row before this one.
  void StoreCutOffMerge(const core::Session& session, int earlier) const {
    EditStore([&](storage::SqliteStore& store) {
      ASSERT_TRUE(store.PutSession(session, storage::SessionDigest(session)).ok());
      for (int i = 0; i <= earlier; ++i) {
        ASSERT_TRUE(store.SetSessionState(session.header.id, SessionState::kMerging, "").ok());
        if (i < earlier) ASSERT_TRUE(store.RecoverInterruptedMerges(1000).ok());
      }
    });
  }

  SessionState StateOf(const std::string& id) {
    auto got = client_->GetSession(id);
    EXPECT_TRUE(got.ok()) << got.status().ToString();
    return got.ok() ? got->summary.state : SessionState::kReceived;
  }

  TempDir dir_;
  std::unique_ptr<ExomapServer> server_;
  std::unique_ptr<client::ExomapClient> client_;
};

TEST_F(SessionServiceTest, AnUpperCaseIdAndItsLowerCaseAreOneSession) {
  StartServer();
  const core::Session lower = Synthetic(7);
  const core::Session upper = Synthetic(7, Upper(lower.header.id));
  ASSERT_NE(upper.header.id, lower.header.id);

  auto first = client_->UploadSession(upper);
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_FALSE(first->already_stored);
  EXPECT_EQ(first->session.id, lower.header.id) << "stored under the lower-case id";

  auto found = client_->GetSession(lower.header.id);
  ASSERT_TRUE(found.ok()) << found.status().ToString();
  EXPECT_EQ(found->summary.id, lower.header.id);
  EXPECT_TRUE(client_->GetSession(upper.header.id).ok());

  auto again = client_->UploadSession(lower);
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_TRUE(again->already_stored) << "the same UUID in lower case is the same session";
  auto listed = client_->ListSessions();
  ASSERT_TRUE(listed.ok());
  EXPECT_EQ(listed->size(), 1u);

  auto watched = client_->WatchSession(upper.header.id, {}, std::chrono::seconds(300));
  ASSERT_TRUE(watched.ok()) << watched.status().ToString();
  EXPECT_TRUE(watched->done);
  EXPECT_TRUE(client_->GetTrajectory(upper.header.id).ok());
}

TEST_F(SessionServiceTest, IdsThatAreNotUuidsAreRefusedBoundedAndEscaped) {
  StartServer();
  const std::string hostile = "x\n\x1b[31mred" + std::string(2 << 20, 'a');
  for (auto status : {client_->GetSession(hostile).status(),
                      client_->DeleteSession(hostile).status(),
                      client_->RemergeSession(hostile).status(),
                      client_->GetTrajectory(hostile).status()}) {
    EXPECT_EQ(status.code(), core::StatusCode::kInvalidArgument) << status.ToString();
    EXPECT_LT(status.message().size(), 1024u);
    EXPECT_EQ(status.message().find('\n'), std::string::npos) << status.message();
    EXPECT_EQ(status.message().find('\x1b'), std::string::npos) << status.message();
    EXPECT_NE(status.message().find("x\\n\\x1b[31mred"), std::string::npos) << status.message();
  }
  core::Session bad = Synthetic(3, hostile);
  auto upload = client_->UploadSession(bad);
  EXPECT_EQ(upload.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_LT(upload.status().message().size(), 1024u);
  EXPECT_EQ(upload.status().message().find('\x1b'), std::string::npos);
  EXPECT_NE(upload.status().message().find("must be a UUID"), std::string::npos)
      << "the reason, at the end of core's message, survives the bound: "
      << upload.status().message();
}

TEST_F(SessionServiceTest, AMergeCutOffByACrashIsMergedAtTheNextStart) {
  const core::Session session = Synthetic(11);
  StoreCutOffMerge(session, /*earlier=*/0);
  StartServer();
  auto watched = client_->WatchSession(session.header.id, {}, std::chrono::seconds(300));
  ASSERT_TRUE(watched.ok()) << watched.status().ToString();
  EXPECT_TRUE(watched->done);
  EXPECT_EQ(watched->state, SessionState::kMerged) << watched->reason;
}

TEST_F(SessionServiceTest, AMergeCutOffThreeTimesInARowIsRejectedAndCanBeRemerged) {
  const core::Session session = Synthetic(12);
  StoreCutOffMerge(session, /*earlier=*/2);
  StartServer();
  auto got = client_->GetSession(session.header.id);
  ASSERT_TRUE(got.ok());
  EXPECT_EQ(got->summary.state, SessionState::kRejected);
  EXPECT_NE(got->summary.reason.find("cut off 3 times in a row"), std::string::npos)
      << got->summary.reason;
  ASSERT_TRUE(client_->RemergeSession(session.header.id).ok());
  auto watched = client_->WatchSession(session.header.id, {}, std::chrono::seconds(300));
  ASSERT_TRUE(watched.ok()) << watched.status().ToString();
  EXPECT_EQ(watched->state, SessionState::kMerged) << watched->reason;
}

// A session left merging while the daemon runs (its merge is not the one running) can be
// deleted and merged again by an admin; the store, not the handler, refuses a running one.
TEST_F(SessionServiceTest, ASessionLeftMergingButNotRunningCanBeRemergedAndDeleted) {
  StartServer();
  const core::Session a = Synthetic(21);
  const core::Session b = Synthetic(22);
  for (const core::Session* s : {&a, &b}) {
    ASSERT_TRUE(client_->UploadSession(*s).ok());
    auto watched = client_->WatchSession(s->header.id, {}, std::chrono::seconds(300));
    ASSERT_TRUE(watched.ok()) << watched.status().ToString();
  }
  ASSERT_TRUE(client_->Rollback(0).ok());
  EditStore([&](storage::SqliteStore& store) {  // a second connection, as a crash leaves it
    for (const core::Session* s : {&a, &b}) {
      ASSERT_TRUE(store.SetSessionState(s->header.id, SessionState::kMerging, "").ok());
    }
  });
  ASSERT_EQ(StateOf(a.header.id), SessionState::kMerging);

  auto deleted = client_->DeleteSession(a.header.id);
  EXPECT_TRUE(deleted.ok()) << deleted.status().ToString();
  EXPECT_EQ(client_->GetSession(a.header.id).status().code(), core::StatusCode::kNotFound);

  auto remerged = client_->RemergeSession(b.header.id);
  ASSERT_TRUE(remerged.ok()) << remerged.status().ToString();
  auto watched = client_->WatchSession(b.header.id, {}, std::chrono::seconds(300));
  ASSERT_TRUE(watched.ok()) << watched.status().ToString();
  EXPECT_EQ(watched->state, SessionState::kMerged) << watched->reason;
}

TEST_F(SessionServiceTest, ASecondServerOnTheSameStoreRefusesToStart) {
  StartServer();
  auto second = ExomapServer::Start(Config());
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), core::StatusCode::kFailedPrecondition);
  const std::string& message = second.status().message();
  EXPECT_NE(message.find("is in use by another exomapd (pid " + std::to_string(getpid())),
            std::string::npos)
      << message;
  EXPECT_NE(message.find(std::filesystem::path(Config().store_path).filename().string()),
            std::string::npos)
      << message;
  EXPECT_TRUE(client_->ListSessions().ok()) << "the first keeps serving";
  StopServer();
  auto after = ExomapServer::Start(Config());
  EXPECT_TRUE(after.ok()) << "the lock goes with the server: " << after.status().ToString();
}

}  // namespace
}  // namespace exomap::server
