// The status mapping both sides use (api/grpc_status.h): what the daemon answers is what the
// client library reports.

#include "api/grpc_status.h"

#include <gtest/gtest.h>

namespace exomap::api {
namespace {

using core::StatusCode;

TEST(GrpcStatusTest, EveryCoreCodeSurvivesTheRoundTripWithItsMessage) {
  for (StatusCode code : {StatusCode::kInvalidArgument, StatusCode::kNotFound,
                          StatusCode::kAlreadyExists, StatusCode::kFailedPrecondition,
                          StatusCode::kResourceExhausted, StatusCode::kDeadlineExceeded,
                          StatusCode::kDataLoss, StatusCode::kUnavailable, StatusCode::kInternal}) {
    const core::Status back = FromGrpcStatus(ToGrpcStatus(core::Status(code, "why")));
    EXPECT_EQ(back.code(), code) << core::StatusCodeName(code);
    EXPECT_EQ(back.message(), "why");
  }
  EXPECT_TRUE(FromGrpcStatus(ToGrpcStatus(core::Status::Ok())).ok());
}

TEST(GrpcStatusTest, GrpcCodesCoreHasNoWordForReadAsTheNearestCoreCode) {
  EXPECT_EQ(FromGrpcCode(grpc::StatusCode::OUT_OF_RANGE), StatusCode::kInvalidArgument);
  EXPECT_EQ(FromGrpcCode(grpc::StatusCode::CANCELLED), StatusCode::kInternal);
  EXPECT_EQ(FromGrpcCode(grpc::StatusCode::UNIMPLEMENTED), StatusCode::kInternal);
}

TEST(GrpcStatusTest, AnUnreachableDaemonIsSaidSo) {
  const core::Status s = FromGrpcStatus(grpc::Status(grpc::StatusCode::UNAVAILABLE, ""));
  EXPECT_EQ(s.code(), StatusCode::kUnavailable);
  EXPECT_EQ(s.message(), "exomapd is not reachable");
}

}  // namespace
}  // namespace exomap::api
