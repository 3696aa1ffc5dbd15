#include "server/parse_error_interceptor.h"

#include <google/protobuf/descriptor.h>

#include <string>

namespace exomap::server {
namespace {

using grpc::experimental::InterceptionHookPoints;

// The request message's full name of a method path such as "/exomap.v1.MapService/PlanPath",
// or "request" when the path names no method this binary knows.
std::string RequestTypeOf(const char* method_path) {
  std::string name = method_path ? method_path : "";
  if (!name.empty() && name[0] == '/') name.erase(0, 1);
  const size_t slash = name.rfind('/');
  if (slash != std::string::npos) name[slash] = '.';
  const google::protobuf::MethodDescriptor* method =
      google::protobuf::DescriptorPool::generated_pool()->FindMethodByName(name);
  return method ? method->input_type()->full_name() : "request";
}

// One call's watch: remembers that its request did not parse and rewrites the status gRPC
// then sends.
class ParseErrorInterceptor final : public grpc::experimental::Interceptor {
 public:
  explicit ParseErrorInterceptor(const char* method_path) : method_path_(method_path) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::POST_RECV_MESSAGE) &&
        methods->GetRecvMessage() == nullptr) {
      unparsable_ = true;
    }
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS) &&
        unparsable_ && methods->GetSendStatus().error_code() == grpc::StatusCode::INTERNAL) {
      methods->ModifySendStatus(grpc::Status(
          grpc::StatusCode::INVALID_ARGUMENT,
          "the request could not be read as the message " + RequestTypeOf(method_path_) +
              " (wrong method, or bytes that are not that protobuf message)"));
    }
    methods->Proceed();
  }

 private:
  const char* method_path_;
  bool unparsable_ = false;
};

class ParseErrorInterceptorFactory final
    : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    // Streams read their own messages and say what failed (UploadSession does).
    if (info->type() != grpc::experimental::ServerRpcInfo::Type::UNARY) return nullptr;
    return new ParseErrorInterceptor(info->method());
  }
};

}  // namespace

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> ParseErrorInterceptors() {
  return std::make_unique<ParseErrorInterceptorFactory>();
}

}  // namespace exomap::server
