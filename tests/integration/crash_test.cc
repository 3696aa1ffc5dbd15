// A kill at any moment loses nothing that was acknowledged and leaves nothing partial:
// exomapd is SIGKILLed in the middle of uploads, restarted, and the store is checked.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "api/session_convert.h"
#include "client/bundle/synthetic_bundle.h"
#include "client/exomap_client.h"
#include "exomap/v1/session_service.grpc.pb.h"
#include "storage/sqlite_store.h"
#include "tests/integration/daemon_process.h"

namespace exomap::testing {
namespace {

std::string IntegrityCheck(const std::filesystem::path& db_path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return "cannot open";
  }
  std::string result;
  sqlite3_exec(
      db, "PRAGMA integrity_check",
      [](void* out, int, char** values, char**) {
        *static_cast<std::string*>(out) += values[0] ? values[0] : "";
        return 0;
      },
      &result, nullptr);
  sqlite3_close(db);
  return result;
}

core::Session MakeSession(uint32_t seed, int keyframes) {
  client::SyntheticSessionOptions options;
  options.seed = seed;
  options.keyframes = keyframes;
  return client::MakeSyntheticSession(options);
}

// Every stored session is whole: its keyframe count matches its vertices, and every blob of
// every keyframe reads back with a valid checksum.
void ExpectEverySessionWhole(const std::filesystem::path& store_path) {
  auto store = storage::SqliteStore::Open(store_path);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  auto page = (*store)->ListSessions(1000, "");
  ASSERT_TRUE(page.ok());
  for (const core::SessionSummary& s : page->sessions) {
    EXPECT_EQ(s.keyframe_count, s.vertex_count) << s.id;
    auto header = (*store)->GetSessionHeader(s.id);
    ASSERT_TRUE(header.ok()) << header.status().ToString();
    for (const core::Vertex& v : header->vertices) {
      for (core::BlobKind kind : {core::BlobKind::kColor, core::BlobKind::kDepth,
                                  core::BlobKind::kCloud}) {
        auto blob = (*store)->GetBlob(s.id, v.id, kind);
        EXPECT_TRUE(blob.ok()) << s.id << " vertex " << v.id << ": " << blob.status().ToString();
      }
    }
  }
}

// An upload stream left open: the header and the first `keyframes` keyframes are sent,
// and the stream is neither closed nor finished.
struct OpenUpload {
  std::unique_ptr<v1::SessionService::Stub> stub;
  grpc::ClientContext context;
  v1::UploadSessionResponse response;
  std::unique_ptr<grpc::ClientWriter<v1::UploadSessionRequest>> writer;

  bool Start(const std::string& address, const core::Session& session, size_t keyframes) {
    stub = v1::SessionService::NewStub(
        grpc::CreateChannel(address, grpc::InsecureChannelCredentials()));
    writer = stub->UploadSession(&context, &response);
    v1::UploadSessionRequest request;
    api::ToProto(session.header, request.mutable_header());
    if (!writer->Write(request)) return false;
    for (size_t i = 0; i < keyframes; ++i) {
      request.Clear();
      api::ToProto(session.keyframes.at(i), request.mutable_keyframe());
      if (!writer->Write(request)) return false;
    }
    return true;
  }
};

TEST(CrashTest, KillInTheMiddleOfAnUploadLeavesNoPartialSession) {
  TempDir dir;
  const auto store = dir.path() / "exomap.db";
  DaemonProcess daemon;
  ASSERT_TRUE(daemon.Start(store)) << daemon.error();

  // Send the header and half of the keyframes, then kill the daemon with the stream open.
  OpenUpload upload;
  ASSERT_TRUE(upload.Start(daemon.address(), MakeSession(3, 6), 3));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(daemon.Stop(SIGKILL), -SIGKILL);
  EXPECT_FALSE(upload.writer->Finish().ok());

  EXPECT_EQ(IntegrityCheck(store), "ok");
  ASSERT_TRUE(daemon.Start(store)) << daemon.error();
  client::ExomapClient client(daemon.address());
  auto sessions = client.ListSessions();
  ASSERT_TRUE(sessions.ok()) << sessions.status().ToString();
  EXPECT_TRUE(sessions->empty());
}

TEST(CrashTest, SigtermDiscardsAnUnfinishedUploadWholeAndExitsCleanly) {
  TempDir dir;
  const auto store = dir.path() / "exomap.db";
  const auto config = dir.path() / "exomapd.yaml";
  std::ofstream(config) << "shutdown_grace_seconds: 1\n";
  DaemonProcess daemon;
  ASSERT_TRUE(daemon.Start(store, {"--config", config.string()})) << daemon.error();

  // Every keyframe is sent but the stream is never closed: the upload is still in flight.
  OpenUpload upload;
  ASSERT_TRUE(upload.Start(daemon.address(), MakeSession(5, 3), 3));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto before = std::chrono::steady_clock::now();
  EXPECT_EQ(daemon.Stop(SIGTERM), 0);
  EXPECT_LT(std::chrono::steady_clock::now() - before, std::chrono::seconds(8))
      << "shutdown should take about the 1 s grace period";
  EXPECT_FALSE(upload.writer->Finish().ok());

  auto reopened = storage::SqliteStore::Open(store);
  ASSERT_TRUE(reopened.ok());
  auto page = (*reopened)->ListSessions(10, "");
  ASSERT_TRUE(page.ok());
  EXPECT_TRUE(page->sessions.empty()) << "an upload cut off by shutdown must store nothing";
  EXPECT_EQ(IntegrityCheck(store), "ok");
}

// The same content under a new id, so that every upload stores a new session.
core::Session WithId(core::Session session, int n) {
  char id[40];
  std::snprintf(id, sizeof(id), "00000000-0000-4000-8000-%012d", n);
  session.header.id = id;
  return session;
}

TEST(CrashTest, AcknowledgedUploadsSurviveKillsAtRandomMoments) {
  TempDir dir;
  const auto store = dir.path() / "exomap.db";
  const core::Session base = MakeSession(100, 12);
  std::mt19937 rng(42);
  std::mutex mutex;
  std::set<std::string> acknowledged;
  std::atomic<int> next_id{0};
  for (int round = 0; round < 6; ++round) {
    DaemonProcess daemon;
    ASSERT_TRUE(daemon.Start(store)) << daemon.error();
    std::atomic<bool> stop{false};
    std::atomic<int> stored_this_round{0};
    std::thread uploader([&] {
      client::ExomapClient client(daemon.address());
      while (!stop) {
        auto result = client.UploadSession(WithId(base, next_id++));
        if (!result.ok()) return;
        std::lock_guard<std::mutex> lock(mutex);
        acknowledged.insert(result->session.id);
        ++stored_this_round;
      }
    });
    // Kill at a random moment after the first acknowledged upload of the round, so that the
    // kill lands anywhere in a later upload: streaming, validating, or committing.
    for (int i = 0; i < 600 && stored_this_round == 0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(rng() % 400));
    EXPECT_EQ(daemon.Stop(SIGKILL), -SIGKILL);
    stop = true;
    uploader.join();

    ASSERT_EQ(IntegrityCheck(store), "ok") << "round " << round;
    ExpectEverySessionWhole(store);
    auto reopened = storage::SqliteStore::Open(store);
    ASSERT_TRUE(reopened.ok());
    for (const std::string& id : acknowledged) {
      EXPECT_TRUE((*reopened)->GetSessionSummary(id).ok())
          << "acknowledged session " << id << " lost after SIGKILL in round " << round;
    }
  }
  EXPECT_GE(acknowledged.size(), 6u) << "every round should have stored a session";

  // Merges cut off by the kills are redone at the next start: every session ends merged,
  // or, when the kills cut its merge off 3 times in a row (the bound that keeps a session
  // whose merge crashes exomapd from crashing it at every start), rejected saying so, and
  // then merged by a RemergeSession.
  DaemonProcess daemon;
  ASSERT_TRUE(daemon.Start(store)) << daemon.error();
  client::ExomapClient client(daemon.address());
  for (const std::string& id : acknowledged) {
    auto last = client.WatchSession(id, {}, std::chrono::seconds(300));
    ASSERT_TRUE(last.ok()) << id << ": " << last.status().ToString();
    if (last->state == core::SessionState::kRejected) {
      EXPECT_THAT(last->reason, ::testing::HasSubstr("cut off 3 times in a row")) << id;
      ASSERT_TRUE(client.RemergeSession(id).ok()) << id;
      last = client.WatchSession(id, {}, std::chrono::seconds(300));
      ASSERT_TRUE(last.ok()) << id << ": " << last.status().ToString();
    }
    EXPECT_EQ(last->state, core::SessionState::kMerged) << id << ": " << last->reason;
  }
}

}  // namespace
}  // namespace exomap::testing
