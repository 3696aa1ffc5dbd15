#include "server/reflection_v1.h"

#include <grpcpp/generic/generic_stub.h>

#include <string>
#include <vector>

namespace exomap::server {
namespace {

namespace v1 = grpc::reflection::v1;

// gRPC's own v1alpha service. Its messages are compiled into libgrpc++_reflection, and ours
// of the same names may not be linked beside them (the descriptor pool aborts on the second
// registration), so it is called with raw bytes. A gRPC that serves v1 itself (1.55 on)
// would make this service, and proto/grpc/reflection/v1, unnecessary.
constexpr char kV1alphaMethod[] = "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo";

grpc::ByteBuffer BytesOf(const google::protobuf::Message& message) {
  const std::string bytes = message.SerializeAsString();
  grpc::Slice slice(bytes);
  return grpc::ByteBuffer(&slice, 1);
}

bool ParseInto(const grpc::ByteBuffer& buffer, google::protobuf::Message* message) {
  std::vector<grpc::Slice> slices;
  if (!buffer.Dump(&slices).ok()) return false;
  std::string bytes;
  for (const grpc::Slice& s : slices) {
    bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  }
  return message->ParseFromString(bytes);
}

// One v1alpha call on the in-process channel, driven step by step on its own queue.
class V1alphaCall {
 public:
  V1alphaCall(const std::shared_ptr<grpc::Channel>& channel, grpc::ClientContext* context)
      : stub_(channel), call_(stub_.PrepareCall(context, kV1alphaMethod, &queue_)) {
    call_->StartCall(this);
    started_ = Await();
  }
  ~V1alphaCall() {
    queue_.Shutdown();
    void* tag;
    bool ok;
    while (queue_.Next(&tag, &ok)) {
    }
  }

  // Sends one request and returns its answer; false when the call has ended.
  bool Ask(const v1::ServerReflectionRequest& request, v1::ServerReflectionResponse* answer) {
    if (!started_) return false;
    call_->Write(BytesOf(request), this);
    if (!Await()) return false;
    grpc::ByteBuffer reply;
    call_->Read(&reply, this);
    return Await() && ParseInto(reply, answer);
  }

  // Half-closes and returns the call's status.
  grpc::Status Finish() {
    grpc::Status status;
    if (started_) {
      call_->WritesDone(this);
      Await();
    }
    call_->Finish(&status, this);
    Await();
    return status;
  }

 private:
  // Waits for the one operation in flight; whether it succeeded.
  bool Await() {
    void* tag = nullptr;
    bool ok = false;
    return queue_.Next(&tag, &ok) && ok;
  }

  grpc::CompletionQueue queue_;
  grpc::GenericStub stub_;
  std::unique_ptr<grpc::GenericClientAsyncReaderWriter> call_;
  bool started_ = false;
};

}  // namespace

void ReflectionV1Service::set_backend(std::shared_ptr<grpc::Channel> channel) {
  std::lock_guard<std::mutex> lock(mutex_);
  backend_ = std::move(channel);
}

std::shared_ptr<grpc::Channel> ReflectionV1Service::Backend() {
  std::lock_guard<std::mutex> lock(mutex_);
  return backend_;
}

grpc::Status ReflectionV1Service::ServerReflectionInfo(
    grpc::ServerContext* rpc,
    grpc::ServerReaderWriter<v1::ServerReflectionResponse, v1::ServerReflectionRequest>* stream) {
  const std::shared_ptr<grpc::Channel> backend = Backend();
  if (!backend) return grpc::Status(grpc::StatusCode::UNAVAILABLE, "reflection is starting");
  // The v1alpha call ends when this one does (deadline and cancellation propagate).
  std::unique_ptr<grpc::ClientContext> context = grpc::ClientContext::FromServerContext(*rpc);
  V1alphaCall alpha(backend, context.get());
  v1::ServerReflectionRequest request;
  while (stream->Read(&request)) {
    v1::ServerReflectionResponse answer;  // the same fields as v1alpha's, so the same bytes
    if (!alpha.Ask(request, &answer) || !stream->Write(answer)) break;
  }
  return alpha.Finish();
}

}  // namespace exomap::server
