#pragma once
// AdminService's map-version RPCs: ListVersions, Rollback, RemergeSession and
// RetrainVocabulary. The last three run on the merge worker between merges.

#include "exomap/v1/admin_service.grpc.pb.h"
#include "server/call_deadline.h"
#include "server/service_context.h"

namespace exomap::server {

// Every map version with its parent, head and active flags.
grpc::Status HandleListVersions(ServiceContext& ctx, const v1::ListVersionsRequest& request,
                                v1::ListVersionsResponse* response);

// Moves the head back, reloads the merge index and publishes the version to queries.
// Nothing is rolled back once `deadline` has passed (it waits for a running merge).
grpc::Status HandleRollback(ServiceContext& ctx, const v1::RollbackRequest& request,
                            CallDeadline deadline, v1::RollbackResponse* response);

// Sets a rolled-back or rejected session back to received and queues its merge; nothing
// changes once `deadline` has passed.
grpc::Status HandleRemergeSession(ServiceContext& ctx, const v1::RemergeSessionRequest& request,
                                  CallDeadline deadline, v1::RemergeSessionResponse* response);

// Trains a new vocabulary and re-indexes every keyframe.
grpc::Status HandleRetrainVocabulary(ServiceContext& ctx,
                                     const v1::RetrainVocabularyRequest& request,
                                     v1::RetrainVocabularyResponse* response);

}  // namespace exomap::server
