#include "server/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/security/tls_certificate_provider.h>
#include <grpcpp/security/tls_credentials_options.h>
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>

#include "core/common/file_bytes.h"
#include "exomap/v1/admin_service.grpc.pb.h"
#include "exomap/v1/map_service.grpc.pb.h"
#include "exomap/v1/session_service.grpc.pb.h"
#include "grpc/health/v1/health.pb.h"
#include "server/auth/audit_log.h"
#include "server/auth/authorizer.h"
#include "server/call_slots.h"
#include "server/client_text.h"
#include "server/feature_pool.h"
#include "server/idle_watchdog.h"
#include "server/map_view.h"
#include "server/memory_release.h"
#include "server/background_priority.h"
#include "server/merge_job.h"
#include "server/merge_queue.h"
#include "server/parse_error_interceptor.h"
#include "server/reflection_v1.h"
#include "server/services.h"

namespace exomap::server {
namespace {

// A session whose merge was cut off this many starts in a row is not tried again.
constexpr int64_t kMaxInterruptedMerges = 3;

core::Status EnsureParentDirectory(const std::string& path) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return core::Status::Ok();
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) {
    return core::FailedPrecondition("cannot create store directory " + parent.string() + ": " +
                                    ec.message());
  }
  return core::Status::Ok();
}

// The merge and layer options the config sets; the rest are the stages' defaults.
std::pair<core::merge::MergeOptions, core::pipeline::MapLayerOptions> PipelineOptions(
    const ServerConfig& config) {
  core::merge::MergeOptions merge;
  merge.active_sessions = config.active_sessions;
  merge.displacement = config.merge_limits;
  merge.workers = config.workers;
  merge.features.workers = config.workers;
  core::pipeline::MapLayerOptions layers;
  layers.active_sessions = config.active_sessions;
  layers.session_maps.cache_bytes = config.map_cache_bytes;
  layers.session_maps.moved = config.moved_session_maps == "resample"
                                  ? core::pipeline::MovedSessionMaps::kResample
                                  : core::pipeline::MovedSessionMaps::kCast;
  layers.full_replay = config.benchmark_full_replay;
  layers.workers = config.workers;
  if (config.benchmark_full_replay) {
    spdlog::warn("benchmark_full_replay: every merge that moves a session re-folds the whole map");
  }
  return {merge, layers};
}

// The whole of a PEM file named by config key `key`.
core::StatusOr<std::string> ReadPem(const std::string& key, const std::string& path) {
  core::StatusOr<std::string> text = core::ReadFileBytes(path);
  if (!text.ok() || text->empty()) {
    return core::FailedPrecondition("config key '" + key + "': cannot read " + path);
  }
  return text;
}

// gRPC's TLS credentials for `tls`; client certificates are required and verified against
// tls.client_ca when it is set. gRPC's file watcher reads the files again every
// tls.reload_seconds, so a renewed certificate serves new connections without a restart;
// they are read once here first, so that a missing file stops the start with its name.
core::StatusOr<std::shared_ptr<grpc::ServerCredentials>> TlsCredentials(const TlsConfig& tls) {
  EXOMAP_RETURN_IF_ERROR(ReadPem("tls.cert", tls.cert).status());
  EXOMAP_RETURN_IF_ERROR(ReadPem("tls.key", tls.key).status());
  if (!tls.client_ca.empty()) EXOMAP_RETURN_IF_ERROR(ReadPem("tls.client_ca", tls.client_ca).status());
  auto files = std::make_shared<grpc::experimental::FileWatcherCertificateProvider>(
      tls.key, tls.cert, tls.client_ca, static_cast<unsigned int>(tls.reload_seconds));
  grpc::experimental::TlsServerCredentialsOptions options(files);
  options.watch_identity_key_cert_pairs();
  if (tls.client_ca.empty()) {
    options.set_cert_request_type(GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  } else {
    options.watch_root_certs();
    options.set_cert_request_type(GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  }
  return grpc::experimental::TlsServerCredentials(options);
}

// The credentials of the listening port: TLS when tls.cert is set, else plaintext.
core::StatusOr<std::shared_ptr<grpc::ServerCredentials>> ListenCredentials(
    const ServerConfig& config) {
  if (!config.tls.enabled()) return grpc::InsecureServerCredentials();
  spdlog::info("TLS with {}{}", config.tls.cert,
               config.tls.client_ca.empty() ? "" : "; client certificates required");
  return TlsCredentials(config.tls);
}

// Ends calls whose client sent nothing for `seconds`, with DEADLINE_EXCEEDED and `message`.
std::unique_ptr<IdleWatchdog> Watchdog(double seconds, std::string message) {
  return std::make_unique<IdleWatchdog>(
      std::chrono::duration_cast<IdleWatchdog::Clock::duration>(
          std::chrono::duration<double>(seconds)),
      grpc::StatusCode::DEADLINE_EXCEEDED, std::move(message));
}

// Ends uploads whose client sent nothing for `seconds` (calls.upload_idle_timeout_seconds).
std::unique_ptr<IdleWatchdog> UploadWatchdog(double seconds) {
  return Watchdog(seconds,
                  fmt::format("upload cancelled: nothing received for {:g} s (calls.upload_idle_"
                              "timeout_seconds in the exomapd config); nothing of it was stored, "
                              "upload it again",
                              seconds));
}

// Ends TrackSession streams whose controller sent nothing for `seconds`
// (calls.track_idle_timeout_seconds): a controller that went away frees its thread and slot.
std::unique_ptr<IdleWatchdog> TrackWatchdog(double seconds) {
  return Watchdog(seconds, fmt::format("tracking ended: no keyframe received for {:g} s "
                                       "(calls.track_idle_timeout_seconds in the exomapd "
                                       "config); open a new TrackSession to go on",
                                       seconds));
}

}  // namespace

ExomapServer::ExomapServer() = default;

core::Status ExomapServer::StartAuth() {
  const AuthConfig& auth = ctx_.config.auth;
  if (!auth.tokens_file.empty()) {
    core::StatusOr<std::unique_ptr<auth::Authorizer>> authorizer =
        auth::Authorizer::FromFile(auth.tokens_file);
    if (!authorizer.ok()) return authorizer.status();
    authorizer_ = std::move(authorizer).value();
    spdlog::info("auth: {} tokens and {} certificate names from {}",
                 authorizer_->table()->token_count(), authorizer_->table()->certificate_count(),
                 auth.tokens_file);
  } else {
    authorizer_ = std::make_unique<auth::Authorizer>();
    spdlog::info("auth: no tokens file: every caller may call everything (loopback only)");
  }
  ctx_.auth = authorizer_.get();
  const std::string audit_path =
      auth.audit_log.empty() ? auth::DefaultAuditLogPath(ctx_.config.store_path) : auth.audit_log;
  core::StatusOr<std::unique_ptr<auth::AuditLog>> audit = auth::AuditLog::Open(
      audit_path, {auth.audit_log_max_bytes, auth.audit_log_keep});
  if (!audit.ok()) return audit.status();
  audit_log_ = std::move(audit).value();
  ctx_.audit = audit_log_.get();
  spdlog::info("audit log {}", audit_path);
  return core::Status::Ok();
}

core::Status ExomapServer::ReloadTokens() {
  if (audit_log_) {
    if (core::Status reopened = audit_log_->Reopen(); !reopened.ok()) {
      spdlog::error("SIGHUP: {}; still appending to the file open before", reopened.message());
    }
  }
  core::Status reloaded = authorizer_ ? authorizer_->Reload() : core::Status::Ok();
  if (!reloaded.ok()) {
    spdlog::error("SIGHUP: tokens not reloaded, the previous ones stay in force: {}",
                  reloaded.message());
  } else if (authorizer_ && authorizer_->enabled()) {
    spdlog::info("SIGHUP: {} tokens and {} certificate names reloaded from {}",
                 authorizer_->table()->token_count(), authorizer_->table()->certificate_count(),
                 ctx_.config.auth.tokens_file);
  } else {
    spdlog::info("SIGHUP: no auth.tokens_file configured, nothing to reload");
  }
  return reloaded;
}

core::Status ExomapServer::RecoverInterruptedMerges() {
  core::StatusOr<std::vector<storage::InterruptedMerge>> recovered =
      store_->RecoverInterruptedMerges(kMaxInterruptedMerges);
  if (!recovered.ok()) return recovered.status();
  for (const storage::InterruptedMerge& s : *recovered) {
    spdlog::warn("session {} '{}': its merge was cut off (exomapd crashed or was killed), {} "
                 "time(s) in a row: {}",
                 s.id, ClientText(s.name), s.interruptions,
                 s.rejected ? "rejected, not tried again" : "merged again");
  }
  return core::Status::Ok();
}

core::Status ExomapServer::QueueUnmergedSessions() {
  std::string token;
  do {
    core::StatusOr<core::SessionPage> page = store_->ListSessions(1000, token);
    if (!page.ok()) return page.status();
    for (const core::SessionSummary& s : page->sessions) {
      if (s.state == core::SessionState::kReceived) {
        spdlog::info("session {} '{}' is not merged yet: queued", s.id, ClientText(s.name));
        merge_queue_->Enqueue(s.id);
      }
    }
    token = page->next_page_token;
  } while (!token.empty());
  return core::Status::Ok();
}

core::StatusOr<std::unique_ptr<ExomapServer>> ExomapServer::Start(const ServerConfig& config) {
  EXOMAP_RETURN_IF_ERROR(ValidateConfig(config));
  std::unique_ptr<ExomapServer> server(new ExomapServer());
  server->ctx_.config = config;
  if (server->ctx_.config.store_path.empty()) server->ctx_.config.store_path = DefaultStorePath();
  const std::string& store_path = server->ctx_.config.store_path;
  EXOMAP_RETURN_IF_ERROR(EnsureParentDirectory(store_path));
  if (store_path != ":memory:") {
    core::StatusOr<std::unique_ptr<StoreLock>> lock = StoreLock::Acquire(store_path);
    if (!lock.ok()) return lock.status();
    server->store_lock_ = std::move(lock).value();
  }
  // Security first: a bad certificate or tokens file fails before the map is loaded.
  core::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials = ListenCredentials(config);
  if (!credentials.ok()) return credentials.status();
  EXOMAP_RETURN_IF_ERROR(server->StartAuth());

  storage::StoreOptions store_options;
  store_options.blob_cache_bytes = config.blob_cache_bytes;
  core::StatusOr<std::unique_ptr<storage::SqliteStore>> store =
      storage::SqliteStore::Open(store_path, store_options);
  if (!store.ok()) return store.status();
  server->store_ = std::move(store).value();
  server->ctx_.store = server->store_.get();
  server->ctx_.maps = server->store_.get();
  server->ctx_.sqlite = server->store_.get();
  spdlog::info("store {} (schema version {})", store_path, server->store_->schema_version());
  server->map_view_ = std::make_unique<MapView>();
  server->ctx_.map_view = server->map_view_.get();

  const auto [merge_options, layer_options] = PipelineOptions(config);
  core::StatusOr<std::unique_ptr<MergeJob>> job =
      MergeJob::Create(server->store_.get(), server->store_.get(), merge_options, layer_options);
  if (!job.ok())
    return core::Status(job.status().code(), "cannot load the map: " + job.status().message());
  server->merge_job_ = std::move(job).value();
  MergeJob* merge_job = server->merge_job_.get();
  merge_job->set_map_view(server->map_view_.get());
  merge_job->PublishHead(core::merge::MapEventKind::kLoaded, "", {});  // the head's layers, loaded by Create
  server->ctx_.merge_job = merge_job;
  storage::SqliteStore* store_for_idle = server->store_.get();
  server->merge_queue_ = std::make_unique<MergeQueue>(
      [merge_job, nice = config.background_nice](const std::string& id, ProgressBoard& board,
                                                 const std::atomic<bool>& cancelled) {
        RunThisThreadInTheBackground(nice);  // and the merge's own threads, which inherit it
        merge_job->Run(id, board, cancelled);
      },
      // Idle between merges: the blob cache serves merges, and freed pages go back.
      [store_for_idle] {
        store_for_idle->DropBlobCache();
        ReleaseFreedMemory();
      });
  server->ctx_.merges = server->merge_queue_.get();
  core::pipeline::RetryOptions retries;
  retries.max_automatic_retries = config.automatic_retries;
  merge_job->set_retries(retries, [queue = server->merge_queue_.get()](const std::string& id) {
    queue->Enqueue(id);
  });
  server->feature_pool_ = std::make_unique<FeaturePool>(config.workers, merge_options.features,
                                                         config.background_nice);
  server->ctx_.features = server->feature_pool_.get();
  EXOMAP_RETURN_IF_ERROR(server->RecoverInterruptedMerges());
  EXOMAP_RETURN_IF_ERROR(server->QueueUnmergedSessions());

  server->upload_slots_ = std::make_unique<CallSlots>("uploads", "calls.max_uploads",
                                                      config.calls.max_uploads);
  server->stream_slots_ = std::make_unique<CallSlots>(
      "long-lived streams (WatchMap, WatchSession, TrackSession, UploadSession, ExportMap)",
      "calls.max_streams", config.calls.max_streams);
  server->upload_watchdog_ = UploadWatchdog(config.calls.upload_idle_timeout_seconds);
  server->ctx_.upload_watchdog = server->upload_watchdog_.get();
  server->track_watchdog_ = TrackWatchdog(config.calls.track_idle_timeout_seconds);
  server->ctx_.track_watchdog = server->track_watchdog_.get();
  server->ctx_.upload_slots = server->upload_slots_.get();
  server->ctx_.stream_slots = server->stream_slots_.get();
  server->session_service_ = std::make_unique<SessionServiceImpl>(server->ctx_);
  server->admin_service_ = std::make_unique<AdminServiceImpl>(server->ctx_);
  server->map_service_ = std::make_unique<MapServiceImpl>(server->ctx_);
  server->reflection_v1_ = std::make_unique<ReflectionV1Service>();

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int bound_port = 0;
  builder.AddListeningPort(config.listen, *credentials, &bound_port);
  // Without SO_REUSEPORT gRPC opens exactly the one port asked for: with it, gRPC 1.51 binds
  // a clone listener per extra poller, and for port 0 each clone got a port of its own that
  // nobody was told of (issue 15). It also stops another process sharing our port.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.SetMaxReceiveMessageSize(static_cast<int>(config.max_message_bytes));
  builder.SetMaxSendMessageSize(static_cast<int>(config.max_message_bytes));
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(ParseErrorInterceptors());
  builder.experimental().SetInterceptorCreators(std::move(interceptors));
  builder.RegisterService(server->session_service_.get());
  builder.RegisterService(server->admin_service_.get());
  builder.RegisterService(server->map_service_.get());
  builder.RegisterService(server->reflection_v1_.get());
  server->grpc_server_ = builder.BuildAndStart();
  if (!server->grpc_server_ || bound_port == 0) {
    return core::FailedPrecondition("cannot listen on " + config.listen +
                                    " (address in use or not local?)");
  }
  const std::string host = config.listen.substr(0, config.listen.rfind(':'));
  server->address_ = host + ":" + std::to_string(bound_port);
  server->reflection_v1_->set_backend(server->grpc_server_->InProcessChannel({}));
  // Health of each exomap service by name (what per-service probes ask), and overall ("").
  grpc::HealthCheckServiceInterface* health = server->grpc_server_->GetHealthCheckService();
  for (const char* service : {exomap::v1::SessionService::service_full_name(),
                              exomap::v1::AdminService::service_full_name(),
                              exomap::v1::MapService::service_full_name()}) {
    health->SetServingStatus(service, true);
  }
  health->SetServingStatus(true);
  // gRPC's own health service keeps no protobuf descriptors; ours of the same .proto make
  // reflection able to describe grpc.health.v1.Health to generic tools.
  (void)grpc::health::v1::HealthCheckRequest::descriptor();
  return server;
}

ExomapServer::~ExomapServer() { Shutdown(); }

void ExomapServer::Shutdown() {
  if (!grpc_server_ || ctx_.shutting_down.exchange(true)) return;
  spdlog::info("shutting down: in-flight requests get {} s", ctx_.config.shutdown_grace_seconds);
  grpc_server_->GetHealthCheckService()->SetServingStatus(false);
  grpc_server_->Shutdown(std::chrono::system_clock::now() +
                         std::chrono::seconds(ctx_.config.shutdown_grace_seconds));
  grpc_server_->Wait();
  merge_queue_->Stop();
  merge_queue_.reset();
  merge_job_.reset();
  store_.reset();
  spdlog::info("stopped");
}

void ExomapServer::Wait() {
  if (grpc_server_) grpc_server_->Wait();
}

}  // namespace exomap::server
