// Decodes the input as the upload RPC does one message of its stream: ParseFromArray into an
// UploadSessionRequest, then, as server/handlers/upload_session_handler.cc, a header goes
// through api::FromProto, NormalizedSessionId and ValidateSessionHeader with the
// default upload limits; a keyframe through FromProto and ValidateKeyframe against the
// camera of fuzz_seeds' sessions (a stream's keyframes are checked against its header's).
#include <google/protobuf/stubs/logging.h>

#include <cstdint>

#include "api/session_convert.h"
#include "client/bundle/synthetic_bundle.h"
#include "core/session/session_validation.h"
#include "exomap/v1/session_service.pb.h"
#include "seeds.h"
#include "server/session_id.h"

namespace {

// The camera of the sessions fuzz_seeds writes (seeds.h), so that seed keyframes pass.
const exomap::core::CameraCalibration& SeedCamera() {
  static const exomap::core::CameraCalibration camera =
      exomap::client::MakeSyntheticSession(exomap::fuzz::SeedSessionOptions()).header.camera;
  return camera;
}

}  // namespace

// Silences protobuf's log of every string field that is not UTF-8 (the parse still fails).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  google::protobuf::SetLogHandler(nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace exomap;
  v1::UploadSessionRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;
  const core::UploadLimits limits;
  if (request.has_header()) {
    core::StatusOr<core::SessionHeader> header = api::FromProto(request.header());
    if (header.ok()) {
      header->id = server::NormalizedSessionId(header->id);
      (void)core::ValidateSessionHeader(*header, limits);
    }
  }
  if (request.has_keyframe()) {
    core::StatusOr<core::Keyframe> keyframe = api::FromProto(request.keyframe());
    if (keyframe.ok()) (void)core::ValidateKeyframe(*keyframe, SeedCamera(), limits);
  }
  return 0;
}
