#include "server/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "server/grpc_status.h"
#include "tests/temp_dir.h"

namespace exomap::server {
namespace {

using ::testing::HasSubstr;

// Writes `text` to NAME.yaml in this process's scratch folder (removed at exit).
std::string WriteTemp(const std::string& name, const std::string& text) {
  static const std::filesystem::path dir = exomap::testing::ScratchDir("config");
  auto path = dir / (name + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

TEST(ConfigTest, DefaultsAreValid) {
  ServerConfig config;
  EXPECT_TRUE(ValidateConfig(config).ok());
  EXPECT_EQ(config.listen, "127.0.0.1:50051");
}

TEST(ConfigTest, ExampleConfigInDeployLoads) {
  ServerConfig config;
  core::Status s = LoadConfigFile(std::string(EXOMAP_SOURCE_DIR) + "/deploy/exomapd.yaml", &config);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(config.store_path, "/var/lib/exomap/exomap.db");
  EXPECT_EQ(config.upload_limits.max_cloud_points, 2000000);
  EXPECT_TRUE(ValidateConfig(config).ok());
}

TEST(ConfigTest, FileOverridesDefaults) {
  ServerConfig config;
  ASSERT_TRUE(LoadConfigFile(WriteTemp("cfg", "listen: 0.0.0.0:6000\nmax_message_bytes: 1000\n"
                                              "max_upload_bytes: 5000\nupload_limits:\n"
                                              "  max_vertices: 7\n"),
                             &config)
                  .ok());
  EXPECT_EQ(config.listen, "0.0.0.0:6000");
  EXPECT_EQ(config.max_message_bytes, 1000);
  EXPECT_EQ(config.upload_limits.max_vertices, 7);
}

TEST(ConfigTest, MapCostKeysAreReadAndChecked) {
  ServerConfig config;
  EXPECT_EQ(config.active_sessions, 3);
  ASSERT_TRUE(LoadConfigFile(WriteTemp("map", "active_sessions: 7\nmap_cache_bytes: 1000\n"
                                              "workers: 2\nbenchmark_full_replay: true\n"),
                             &config)
                  .ok());
  EXPECT_EQ(config.active_sessions, 7);
  EXPECT_EQ(config.map_cache_bytes, 1000);
  EXPECT_EQ(config.workers, 2);
  EXPECT_TRUE(config.benchmark_full_replay);
  EXPECT_TRUE(ValidateConfig(config).ok());
  config.active_sessions = -1;
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("active_sessions"));
  config = ServerConfig();
  config.map_cache_bytes = -5;
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("map_cache_bytes"));
  config = ServerConfig();
  config.workers = 1000;
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("workers"));
}

TEST(ConfigTest, AuditLogRotationKeysAreReadAndChecked) {
  ServerConfig config;
  EXPECT_EQ(config.auth.audit_log_max_bytes, 16ll << 20);
  ASSERT_TRUE(LoadConfigFile(WriteTemp("audit", "auth:\n  audit_log: /tmp/a.log\n"
                                                "  audit_log_max_bytes: 0\n  audit_log_keep: 2\n"),
                             &config)
                  .ok());
  EXPECT_EQ(config.auth.audit_log, "/tmp/a.log");
  EXPECT_EQ(config.auth.audit_log_max_bytes, 0);
  EXPECT_EQ(config.auth.audit_log_keep, 2);
  EXPECT_TRUE(ValidateConfig(config).ok());
  config.auth.audit_log_keep = -1;
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("audit_log_keep"));
  EXPECT_THAT(LoadConfigFile(WriteTemp("audit2", "auth:\n  audit_log_rotate: 1\n"), &config)
                  .message(),
              HasSubstr("unknown key 'auth.audit_log_rotate'"));
}

TEST(ConfigTest, TlsReloadSecondsIsReadWithThePathsAndChecked) {
  ServerConfig config;
  EXPECT_EQ(config.tls.reload_seconds, 60);
  ASSERT_TRUE(LoadConfigFile(WriteTemp("tls", "tls:\n  cert: /c.pem\n  key: /k.pem\n"
                                              "  reload_seconds: 5\n"),
                             &config)
                  .ok());
  EXPECT_EQ(config.tls.cert, "/c.pem");
  EXPECT_EQ(config.tls.reload_seconds, 5);
  config.tls.reload_seconds = 0;
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("tls.reload_seconds"));
}

TEST(ConfigTest, MovedSessionMapsAreCastUnlessTheConfigSaysResample) {
  ServerConfig config;
  EXPECT_EQ(config.moved_session_maps, "cast");
  ASSERT_TRUE(LoadConfigFile(WriteTemp("moved", "moved_session_maps: resample\n"), &config).ok());
  EXPECT_EQ(config.moved_session_maps, "resample");
  EXPECT_TRUE(ValidateConfig(config).ok());
  config.moved_session_maps = "warp";
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("moved_session_maps"));
}

TEST(ConfigTest, BackgroundNiceIsReadAndKeptWithinLinuxNiceValues) {
  ServerConfig config;
  EXPECT_EQ(config.background_nice, 10);
  ASSERT_TRUE(LoadConfigFile(WriteTemp("nice", "background_nice: 0\n"), &config).ok());
  EXPECT_EQ(config.background_nice, 0);
  EXPECT_TRUE(ValidateConfig(config).ok());
  for (int bad : {-1, 20}) {
    config.background_nice = bad;
    EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("background_nice")) << bad;
  }
}

TEST(ConfigTest, RetriesAndMergeLimitsAreReadAndChecked) {
  ServerConfig config;
  EXPECT_EQ(config.automatic_retries, 3);
  EXPECT_DOUBLE_EQ(config.merge_limits.max_translation, 0.5);
  ASSERT_TRUE(LoadConfigFile(WriteTemp("retries", "automatic_retries: 0\nmerge_limits:\n"
                                                  "  max_translation_m: 0.25\n"
                                                  "  rotation_rad_per_metre: 0.01\n"),
                             &config)
                  .ok());
  EXPECT_EQ(config.automatic_retries, 0);
  EXPECT_DOUBLE_EQ(config.merge_limits.max_translation, 0.25);
  EXPECT_DOUBLE_EQ(config.merge_limits.rotation_per_metre, 0.01);
  EXPECT_DOUBLE_EQ(config.merge_limits.max_rotation, 0.1) << "keys not given keep their default";
  EXPECT_TRUE(ValidateConfig(config).ok());
  EXPECT_THAT(LoadConfigFile(WriteTemp("limitstypo", "merge_limits:\n  max_translation: 1\n"),
                             &config)
                  .message(),
              HasSubstr("unknown key 'merge_limits.max_translation'"));
  config = ServerConfig();
  config.automatic_retries = -1;
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("automatic_retries"));
  config = ServerConfig();
  config.merge_limits.translation_per_metre = -0.1;
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("merge_limits"));
}

TEST(ConfigTest, TyposAndBadValuesAreErrorsNamingTheKey) {
  ServerConfig config;
  EXPECT_THAT(LoadConfigFile(WriteTemp("typo", "lisen: x\n"), &config).message(),
              HasSubstr("unknown key 'lisen'"));
  EXPECT_THAT(LoadConfigFile(WriteTemp("bad", "max_message_bytes: lots\n"), &config).message(),
              HasSubstr("max_message_bytes"));
  EXPECT_THAT(LoadConfigFile("/nonexistent/exomapd.yaml", &config).message(),
              HasSubstr("/nonexistent/exomapd.yaml"));
  config = ServerConfig();
  config.listen = "localhost";
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("HOST:PORT"));
  config = ServerConfig();
  config.log_level = "loud";
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("log_level"));
}

TEST(ConfigTest, CallBoundsAreReadCheckedAndTyposNamed) {
  ServerConfig config;
  EXPECT_EQ(config.calls.max_uploads, 8);
  EXPECT_EQ(config.calls.max_streams, 64);
  ASSERT_TRUE(LoadConfigFile(WriteTemp("calls", "calls:\n  max_uploads: 2\n  max_streams: 5\n"
                                                "  upload_idle_timeout_seconds: 0.25\n"),
                             &config)
                  .ok());
  EXPECT_EQ(config.calls.max_uploads, 2);
  EXPECT_EQ(config.calls.max_streams, 5);
  EXPECT_DOUBLE_EQ(config.calls.upload_idle_timeout_seconds, 0.25);
  EXPECT_TRUE(ValidateConfig(config).ok());
  EXPECT_THAT(
      LoadConfigFile(WriteTemp("callstypo", "calls:\n  max_upload: 2\n"), &config).message(),
      HasSubstr("unknown key 'calls.max_upload'"));
  EXPECT_THAT(LoadConfigFile(WriteTemp("callsbad", "calls:\n  max_streams: many\n"), &config)
                  .message(),
              HasSubstr("calls.max_streams"));
  config = ServerConfig();
  config.calls.max_uploads = 0;
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("calls.max_uploads"));
  config = ServerConfig();
  config.calls.max_streams = -1;
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("calls.max_streams"));
  config = ServerConfig();
  config.calls.upload_idle_timeout_seconds = 0;
  EXPECT_THAT(ValidateConfig(config).message(), HasSubstr("calls.upload_idle_timeout_seconds"));
}

TEST(ConfigTest, DefaultStorePathFollowsTheEnvironment) {
  setenv("EXOMAP_STORE", "/tmp/x.db", 1);
  EXPECT_EQ(DefaultStorePath(), "/tmp/x.db");
  unsetenv("EXOMAP_STORE");
  setenv("XDG_DATA_HOME", "/data", 1);
  EXPECT_EQ(DefaultStorePath(), "/data/exomap/exomap.db");
  unsetenv("XDG_DATA_HOME");
}

TEST(GrpcStatusTest, CodesMapOneToOne) {
  EXPECT_EQ(ToGrpcStatus(core::InvalidArgument("x")).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(ToGrpcStatus(core::NotFound("x")).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(ToGrpcStatus(core::AlreadyExists("x")).error_code(), grpc::StatusCode::ALREADY_EXISTS);
  EXPECT_EQ(ToGrpcStatus(core::ResourceExhausted("x")).error_code(),
            grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(ToGrpcStatus(core::DataLoss("x")).error_code(), grpc::StatusCode::DATA_LOSS);
  EXPECT_EQ(ToGrpcStatus(core::Internal("boom")).error_message(), "boom");
  EXPECT_TRUE(ToGrpcStatus(core::Status::Ok()).ok());
}

// Core's validation messages quote what the client sent; the status made of them is short
// and has no control bytes, and keeps the reason at its end.
TEST(GrpcStatusTest, MessagesAreBoundedAndFreeOfControlBytes) {
  const std::string id = "\x1b[31m\n" + std::string(4 << 20, 'a');
  const grpc::Status status = ToGrpcStatus(
      core::InvalidArgument("session id '" + id + "' must be a UUID (8-4-4-4-12 digits)"));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  const std::string& message = status.error_message();
  EXPECT_LE(message.size(), 1024u);
  EXPECT_EQ(message.find('\x1b'), std::string::npos);
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_THAT(message, ::testing::StartsWith("session id '\\x1b[31m\\naaa"));
  EXPECT_THAT(message, ::testing::HasSubstr(" bytes omitted)..."));
  EXPECT_THAT(message, ::testing::EndsWith("aaa' must be a UUID (8-4-4-4-12 digits)"));
  EXPECT_EQ(ToGrpcStatus(core::NotFound("caf\xc3\xa9 \"x\"")).error_message(),
            "caf\xc3\xa9 \"x\"")
      << "a short message keeps its UTF-8 and quotes";
}

}  // namespace
}  // namespace exomap::server
