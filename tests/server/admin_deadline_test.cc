// Admin calls whose deadline passed while they waited (behind a running merge) change
// nothing: Rollback, RemergeSession and DeleteSession check the deadline right before they
// apply, so a caller told DEADLINE_EXCEEDED finds the store and the map as they were.

#include <gtest/gtest.h>

#include <filesystem>
#include <future>
#include <thread>

#include "server/handlers/session_handlers.h"
#include "server/handlers/version_handlers.h"
#include "server/merge_queue.h"
#include "storage/sqlite_store.h"

namespace exomap::server {
namespace {

constexpr char kSessionId[] = "0b7a4c1e-2f4d-4a8e-9c3b-5d6e7f8a9b0c";
constexpr char kHold[] = "hold";  // the merge the tests keep running

class AdminDeadlineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("exomap-admin-deadline-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    auto store = storage::SqliteStore::Open(dir_ / "exomap.db");
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    store_ = std::move(store).value();
    queue_ = std::make_unique<MergeQueue>(
        [this](const std::string& id, ProgressBoard&, const std::atomic<bool>&) {
          if (id != kHold) return;
          started_.set_value();
          release_future_.wait();
        });
    ctx_.store = store_.get();
    ctx_.maps = store_.get();
    ctx_.merges = queue_.get();
    ASSERT_TRUE(store_->PutSession(OneVertexSession(), "digest").ok());
  }

  void TearDown() override {
    queue_->Stop();
    queue_.reset();
    store_.reset();
    std::filesystem::remove_all(dir_);
  }

  static core::Session OneVertexSession() {
    core::Session session;
    session.header.id = kSessionId;
    session.header.name = "deadline test";
    session.header.vertices.push_back(core::Vertex{});
    core::Keyframe keyframe;
    keyframe.color_png = "colour";
    keyframe.depth_png = "depth";
    session.keyframes.push_back(keyframe);
    return session;
  }

  // Runs `call` with a deadline that passes while it waits behind a running merge: the
  // merge is released only once the deadline is behind us. Returns the call's status.
  template <typename Call>
  grpc::Status CallWhileAMergeRunsPastTheDeadline(Call call) {
    queue_->Enqueue(kHold);
    started_future_.wait();
    const CallDeadline deadline =
        std::chrono::system_clock::now() + kDeadlineMargin + std::chrono::milliseconds(50);
    std::future<grpc::Status> status =
        std::async(std::launch::async, [&] { return call(deadline); });
    queue_->WaitUntilTasksQueued(1);          // the call waits for the merge worker
    std::this_thread::sleep_until(deadline);  // the time under test, not a synchronisation
    release_.set_value();
    return status.get();
  }

  core::SessionState StateOfTheSession() {
    auto summary = store_->GetSessionSummary(kSessionId);
    EXPECT_TRUE(summary.ok()) << summary.status().ToString();
    return summary.ok() ? summary->state : core::SessionState::kReceived;
  }

  std::filesystem::path dir_;
  std::unique_ptr<storage::SqliteStore> store_;
  std::unique_ptr<MergeQueue> queue_;
  ServiceContext ctx_;
  std::promise<void> started_;
  std::promise<void> release_;
  std::shared_future<void> started_future_ = started_.get_future().share();
  std::shared_future<void> release_future_ = release_.get_future().share();
};

TEST_F(AdminDeadlineTest, ARemergeWhoseDeadlinePassedBehindAMergeLeavesTheSessionAsItWas) {
  ASSERT_TRUE(store_->SetSessionState(kSessionId, core::SessionState::kRejected, "test").ok());
  v1::RemergeSessionRequest request;
  request.set_id(kSessionId);
  v1::RemergeSessionResponse response;
  const grpc::Status status = CallWhileAMergeRunsPastTheDeadline([&](CallDeadline deadline) {
    return HandleRemergeSession(ctx_, request, deadline, &response);
  });
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  EXPECT_EQ(status.error_message(),
            std::string("the call's deadline passed before the remerge of session ") + kSessionId +
                " could be applied; nothing was changed");
  queue_->WaitUntilIdle();
  EXPECT_EQ(StateOfTheSession(), core::SessionState::kRejected);

  // Without a deadline the same call applies.
  EXPECT_TRUE(HandleRemergeSession(ctx_, request, CallDeadline::max(), &response).ok());
  EXPECT_EQ(StateOfTheSession(), core::SessionState::kReceived);
}

TEST_F(AdminDeadlineTest, ARollbackWhoseDeadlinePassedBehindAMergeKeepsTheHead) {
  core::MapState state;
  state.version = 1;
  state.sessions = {kSessionId};
  state.poses[{kSessionId, 0}] = core::Pose();
  ASSERT_TRUE(store_->CommitVersion(state, kSessionId, core::SessionState::kMerged, "", {}).ok());
  v1::RollbackRequest request;
  request.set_to_version(0);
  v1::RollbackResponse response;
  const grpc::Status status = CallWhileAMergeRunsPastTheDeadline(
      [&](CallDeadline deadline) { return HandleRollback(ctx_, request, deadline, &response); });
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  EXPECT_NE(status.error_message().find("the rollback to version 0"), std::string::npos);
  auto head = store_->LoadHead();
  ASSERT_TRUE(head.ok()) << head.status().ToString();
  EXPECT_EQ(head->version, 1);
  EXPECT_EQ(StateOfTheSession(), core::SessionState::kMerged);
}

TEST_F(AdminDeadlineTest, ADeleteWhoseDeadlinePassedDeletesNothing) {
  ASSERT_TRUE(store_->SetSessionState(kSessionId, core::SessionState::kRejected, "test").ok());
  v1::DeleteSessionRequest request;
  request.set_id(kSessionId);
  v1::DeleteSessionResponse response;
  const CallDeadline passed = std::chrono::system_clock::now() - std::chrono::seconds(1);
  const grpc::Status status = HandleDeleteSession(ctx_, request, passed, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  EXPECT_EQ(StateOfTheSession(), core::SessionState::kRejected);

  EXPECT_TRUE(HandleDeleteSession(ctx_, request, CallDeadline::max(), &response).ok());
  EXPECT_EQ(store_->GetSessionSummary(kSessionId).status().code(), core::StatusCode::kNotFound);
}

}  // namespace
}  // namespace exomap::server
