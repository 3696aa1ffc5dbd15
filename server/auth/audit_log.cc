#include "server/auth/audit_log.h"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "server/client_text.h"

namespace exomap::server::auth {
namespace {

// UTC now as 2026-12-17T04:54:05.123Z.
std::string UtcNow() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const int millis = static_cast<int>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[40];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%S", &utc);
  char out[48];
  std::snprintf(out, sizeof(out), "%s.%03dZ", text, millis);
  return out;
}

const char* CodeName(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return "OK";
    case grpc::StatusCode::CANCELLED:
      return "CANCELLED";
    case grpc::StatusCode::INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND:
      return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS:
      return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED:
      return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION:
      return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED:
      return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE:
      return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED:
      return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL:
      return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE:
      return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS:
      return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED:
      return "UNAUTHENTICATED";
    default:
      return "UNKNOWN";
  }
}

}  // namespace

std::string DefaultAuditLogPath(const std::string& store_path) {
  std::filesystem::path store(store_path);
  return (store.parent_path() / (store.stem().string() + ".audit.log")).string();
}

core::StatusOr<std::unique_ptr<AuditLog>> AuditLog::Open(const std::string& path) {
  std::unique_ptr<AuditLog> log(new AuditLog());
  log->path_ = path;
  log->file_ = std::fopen(path.c_str(), "a");
  if (!log->file_) {
    return core::FailedPrecondition("auth.audit_log: cannot open " + path +
                                    " for appending: " + std::strerror(errno));
  }
  return log;
}

AuditLog::~AuditLog() {
  if (file_) std::fclose(file_);
}

void AuditLog::Write(const AuditRecord& r) {
  const std::string line = UtcNow() + " rpc=" + r.rpc + " arg=\"" + ClientText(r.argument) +
                           "\" who=\"" + (r.who.empty() ? std::string("-") : ClientText(r.who)) +
                           "\" role=" + (r.role ? RoleName(*r.role) : "-") + " peer=\"" +
                           ClientText(r.peer) + "\" status=" + CodeName(r.status.error_code()) +
                           " message=\"" + ClientText(r.status.error_message()) + "\"\n";
  std::lock_guard<std::mutex> lock(mutex_);
  if (std::fputs(line.c_str(), file_) < 0 || std::fflush(file_) != 0) {
    spdlog::error("audit log {}: write failed: {}", path_, std::strerror(errno));
  }
}

}  // namespace exomap::server::auth
