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

core::StatusOr<std::unique_ptr<AuditLog>> AuditLog::Open(const std::string& path,
                                                        AuditRotation rotation) {
  std::unique_ptr<AuditLog> log(new AuditLog());
  log->path_ = path;
  log->rotation_ = rotation;
  std::lock_guard<std::mutex> lock(log->mutex_);
  EXOMAP_RETURN_IF_ERROR(log->OpenLocked());
  return log;
}

AuditLog::~AuditLog() {
  if (file_) std::fclose(file_);
}

core::Status AuditLog::OpenLocked() {
  FILE* file = std::fopen(path_.c_str(), "a");
  if (!file) {
    return core::FailedPrecondition("auth.audit_log: cannot open " + path_ +
                                    " for appending: " + std::strerror(errno));
  }
  if (file_) std::fclose(file_);
  file_ = file;
  std::error_code error;
  const auto size = std::filesystem::file_size(path_, error);
  bytes_ = error ? 0 : static_cast<int64_t>(size);
  return core::Status::Ok();
}

core::Status AuditLog::Reopen() {
  std::lock_guard<std::mutex> lock(mutex_);
  return OpenLocked();
}

void AuditLog::RotateLocked() {
  namespace fs = std::filesystem;
  std::error_code error;
  const auto numbered = [&](int k) { return path_ + "." + std::to_string(k); };
  fs::remove(numbered(rotation_.keep), error);
  for (int k = rotation_.keep - 1; k >= 1; --k) {
    if (fs::exists(numbered(k), error)) fs::rename(numbered(k), numbered(k + 1), error);
  }
  if (rotation_.keep > 0) {
    fs::rename(path_, numbered(1), error);
  } else {
    fs::remove(path_, error);
  }
  if (error) {
    spdlog::error("audit log {}: rotation failed ({}); appending to it as it is", path_,
                  error.message());
    return;
  }
  if (core::Status opened = OpenLocked(); !opened.ok()) {
    spdlog::error("audit log {}: {}", path_, opened.message());
  }
}

void AuditLog::Write(const AuditRecord& r) {
  const std::string line = UtcNow() + " rpc=" + r.rpc + " arg=\"" + ClientText(r.argument) +
                           "\" who=\"" + (r.who.empty() ? std::string("-") : ClientText(r.who)) +
                           "\" role=" + (r.role ? RoleName(*r.role) : "-") + " peer=\"" +
                           ClientText(r.peer) + "\" status=" + CodeName(r.status.error_code()) +
                           " message=\"" + ClientText(r.status.error_message()) + "\"\n";
  std::lock_guard<std::mutex> lock(mutex_);
  if (rotation_.max_bytes > 0 && bytes_ > 0 &&
      bytes_ + static_cast<int64_t>(line.size()) > rotation_.max_bytes) {
    RotateLocked();
  }
  if (std::fputs(line.c_str(), file_) < 0 || std::fflush(file_) != 0) {
    spdlog::error("audit log {}: write failed: {}", path_, std::strerror(errno));
    return;
  }
  bytes_ += static_cast<int64_t>(line.size());
}

}  // namespace exomap::server::auth
