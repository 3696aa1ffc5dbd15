#include "server/config.h"

#include <yaml-cpp/yaml.h>

#include <arpa/inet.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <set>
#include <utility>
#include <vector>

#include "core/common/host_port.h"

namespace exomap::server {
namespace {

template <typename T>
core::Status ReadScalar(const YAML::Node& node, const std::string& key, T* out) {
  try {
    *out = node.as<T>();
    return core::Status::Ok();
  } catch (const YAML::Exception& e) {
    return core::InvalidArgument("key '" + key + "': cannot read value '" +
                                 node.as<std::string>("") + "'");
  }
}

core::Status ReadLimits(const YAML::Node& node, core::UploadLimits* limits) {
  for (const auto& item : node) {
    const std::string key = item.first.as<std::string>();
    const std::string full = "upload_limits." + key;
    if (key == "max_image_width") {
      EXOMAP_RETURN_IF_ERROR(ReadScalar(item.second, full, &limits->max_image_width));
    } else if (key == "max_image_height") {
      EXOMAP_RETURN_IF_ERROR(ReadScalar(item.second, full, &limits->max_image_height));
    } else if (key == "max_vertices") {
      EXOMAP_RETURN_IF_ERROR(ReadScalar(item.second, full, &limits->max_vertices));
    } else if (key == "max_cloud_points") {
      EXOMAP_RETURN_IF_ERROR(ReadScalar(item.second, full, &limits->max_cloud_points));
    } else if (key == "max_extent_m") {
      EXOMAP_RETURN_IF_ERROR(ReadScalar(item.second, full, &limits->max_extent_m));
    } else if (key == "max_path_length_m") {
      EXOMAP_RETURN_IF_ERROR(ReadScalar(item.second, full, &limits->max_path_length_m));
    } else if (key == "max_speed_mps") {
      EXOMAP_RETURN_IF_ERROR(ReadScalar(item.second, full, &limits->max_speed_mps));
    } else {
      return core::InvalidArgument("unknown key '" + full + "'");
    }
  }
  return core::Status::Ok();
}

// A key of a section that holds a number, and how it is stored.
struct NumberKey {
  std::string key;
  std::function<core::Status(const YAML::Node&, const std::string& full_key)> read;
};

template <typename T>
NumberKey Number(std::string key, T* value) {
  return {std::move(key),
          [value](const YAML::Node& node, const std::string& full) {
            return ReadScalar(node, full, value);
          }};
}

// Reads a mapping section of file paths (none may be empty) and numbers; any other key is
// an error naming it as section.key.
core::Status ReadSection(const YAML::Node& node, const std::string& section,
                         const std::vector<std::pair<std::string, std::string*>>& paths,
                         const std::vector<NumberKey>& numbers = {}) {
  if (!node.IsMap()) return core::InvalidArgument("key '" + section + "' must be a mapping");
  for (const auto& item : node) {
    const std::string key = item.first.as<std::string>();
    const std::string full = section + "." + key;
    auto path =
        std::find_if(paths.begin(), paths.end(), [&](const auto& k) { return k.first == key; });
    auto number = std::find_if(numbers.begin(), numbers.end(),
                               [&](const NumberKey& k) { return k.key == key; });
    if (path != paths.end()) {
      EXOMAP_RETURN_IF_ERROR(ReadScalar(item.second, full, path->second));
      if (path->second->empty()) return core::InvalidArgument("key '" + full + "' is empty");
    } else if (number != numbers.end()) {
      EXOMAP_RETURN_IF_ERROR(number->read(item.second, full));
    } else {
      return core::InvalidArgument("unknown key '" + full + "'");
    }
  }
  return core::Status::Ok();
}

core::Status ReadTls(const YAML::Node& node, TlsConfig* tls) {
  return ReadSection(node, "tls",
                     {{"cert", &tls->cert}, {"key", &tls->key}, {"client_ca", &tls->client_ca}},
                     {Number("reload_seconds", &tls->reload_seconds)});
}

core::Status ReadAuth(const YAML::Node& node, AuthConfig* auth) {
  return ReadSection(node, "auth",
                     {{"tokens_file", &auth->tokens_file}, {"audit_log", &auth->audit_log}},
                     {Number("audit_log_max_bytes", &auth->audit_log_max_bytes),
                      Number("audit_log_keep", &auth->audit_log_keep)});
}

core::Status ReadCalls(const YAML::Node& node, CallsConfig* calls) {
  if (!node.IsMap()) return core::InvalidArgument("key 'calls' must be a mapping");
  for (const auto& item : node) {
    const std::string key = item.first.as<std::string>();
    const std::string full = "calls." + key;
    if (key == "max_uploads") {
      EXOMAP_RETURN_IF_ERROR(ReadScalar(item.second, full, &calls->max_uploads));
    } else if (key == "max_streams") {
      EXOMAP_RETURN_IF_ERROR(ReadScalar(item.second, full, &calls->max_streams));
    } else if (key == "upload_idle_timeout_seconds") {
      EXOMAP_RETURN_IF_ERROR(ReadScalar(item.second, full, &calls->upload_idle_timeout_seconds));
    } else if (key == "track_idle_timeout_seconds") {
      EXOMAP_RETURN_IF_ERROR(ReadScalar(item.second, full, &calls->track_idle_timeout_seconds));
    } else {
      return core::InvalidArgument("unknown key '" + full + "'");
    }
  }
  return core::Status::Ok();
}

core::Status ReadMergeLimits(const YAML::Node& node, core::DisplacementLimits* limits) {
  if (!node.IsMap()) return core::InvalidArgument("key 'merge_limits' must be a mapping");
  for (const auto& item : node) {
    const std::string key = item.first.as<std::string>();
    const std::string full = "merge_limits." + key;
    double* value = key == "max_translation_m"        ? &limits->max_translation
                    : key == "max_rotation_rad"       ? &limits->max_rotation
                    : key == "translation_per_metre"  ? &limits->translation_per_metre
                    : key == "rotation_rad_per_metre" ? &limits->rotation_per_metre
                                                      : nullptr;
    if (value == nullptr) return core::InvalidArgument("unknown key '" + full + "'");
    EXOMAP_RETURN_IF_ERROR(ReadScalar(item.second, full, value));
  }
  return core::Status::Ok();
}

core::Status ValidateMergeLimits(const core::DisplacementLimits& limits) {
  if (!(limits.max_translation >= 0) || !(limits.max_rotation >= 0) ||
      !(limits.translation_per_metre >= 0) || !(limits.rotation_per_metre >= 0)) {
    return core::InvalidArgument(
        "merge_limits.max_translation_m, max_rotation_rad, translation_per_metre and "
        "rotation_rad_per_metre must be >= 0");
  }
  return core::Status::Ok();
}

core::Status ValidateCalls(const CallsConfig& calls) {
  if (calls.max_uploads < 1 || calls.max_uploads > 4096) {
    return core::InvalidArgument("calls.max_uploads must be 1 to 4096");
  }
  if (calls.max_streams < 1 || calls.max_streams > 65536) {
    return core::InvalidArgument("calls.max_streams must be 1 to 65536");
  }
  if (!(calls.upload_idle_timeout_seconds > 0) || calls.upload_idle_timeout_seconds > 86400) {
    return core::InvalidArgument("calls.upload_idle_timeout_seconds must be in (0, 86400]");
  }
  if (!(calls.track_idle_timeout_seconds > 0) || calls.track_idle_timeout_seconds > 86400) {
    return core::InvalidArgument("calls.track_idle_timeout_seconds must be in (0, 86400]");
  }
  return core::Status::Ok();
}

core::Status ValidateSecurity(const ServerConfig& config) {
  if (config.tls.cert.empty() != config.tls.key.empty()) {
    return core::InvalidArgument("tls.cert and tls.key must be given together");
  }
  if (!config.tls.client_ca.empty() && !config.tls.enabled()) {
    return core::InvalidArgument("tls.client_ca needs tls.cert and tls.key");
  }
  const std::string host = config.listen.substr(0, config.listen.rfind(':'));
  if (!IsLoopbackHost(host) && (!config.tls.enabled() || config.auth.tokens_file.empty())) {
    return core::InvalidArgument(
        "listen address '" + config.listen +
        "' is reachable from other machines: exomapd serves it only with both TLS "
        "(tls.cert, tls.key) and tokens (auth.tokens_file); listen on 127.0.0.1 or set both "
        "(docs/operations.md, Security)");
  }
  return core::Status::Ok();
}

}  // namespace

bool IsLoopbackHost(const std::string& host) {
  if (host == "localhost" || host == "[::1]" || host == "::1") return true;
  in_addr v4{};
  return inet_pton(AF_INET, host.c_str(), &v4) == 1 && (ntohl(v4.s_addr) >> 24) == 127;
}

std::string DefaultStorePath() {
  if (const char* env = std::getenv("EXOMAP_STORE"); env && *env) return env;
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) {
    return (std::filesystem::path(xdg) / "exomap" / "exomap.db").string();
  }
  if (const char* home = std::getenv("HOME"); home && *home) {
    return (std::filesystem::path(home) / ".local" / "share" / "exomap" / "exomap.db").string();
  }
  return "exomap.db";
}

core::Status LoadConfigFile(const std::string& path, ServerConfig* config) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {  // yaml-cpp's message is "bad file: PATH", the path again
    const bool exists = std::filesystem::exists(path);
    return core::InvalidArgument("config " + path + ": " +
                                 (exists ? "cannot be read" : "no such file"));
  } catch (const YAML::Exception& e) {
    return core::InvalidArgument("config " + path + ": " + e.what());
  }
  if (root.IsNull()) return core::Status::Ok();  // an empty file changes nothing
  if (!root.IsMap()) return core::InvalidArgument("config " + path + ": must be a mapping");
  for (const auto& item : root) {
    const std::string key = item.first.as<std::string>();
    const YAML::Node& v = item.second;
    core::Status s;
    if (key == "store") s = ReadScalar(v, key, &config->store_path);
    else if (key == "listen") s = ReadScalar(v, key, &config->listen);
    else if (key == "max_message_bytes") s = ReadScalar(v, key, &config->max_message_bytes);
    else if (key == "max_upload_bytes") s = ReadScalar(v, key, &config->max_upload_bytes);
    else if (key == "blob_cache_bytes") s = ReadScalar(v, key, &config->blob_cache_bytes);
    else if (key == "shutdown_grace_seconds") s = ReadScalar(v, key, &config->shutdown_grace_seconds);
    else if (key == "plan_timeout_seconds") s = ReadScalar(v, key, &config->plan_timeout_seconds);
    else if (key == "log_level") s = ReadScalar(v, key, &config->log_level);
    else if (key == "log_format") s = ReadScalar(v, key, &config->log_format);
    else if (key == "upload_limits") s = ReadLimits(v, &config->upload_limits);
    else if (key == "active_sessions") s = ReadScalar(v, key, &config->active_sessions);
    else if (key == "automatic_retries") s = ReadScalar(v, key, &config->automatic_retries);
    else if (key == "merge_limits") s = ReadMergeLimits(v, &config->merge_limits);
    else if (key == "background_nice") s = ReadScalar(v, key, &config->background_nice);
    else if (key == "map_cache_bytes") s = ReadScalar(v, key, &config->map_cache_bytes);
    else if (key == "moved_session_maps") s = ReadScalar(v, key, &config->moved_session_maps);
    else if (key == "workers") s = ReadScalar(v, key, &config->workers);
    else if (key == "benchmark_full_replay") s = ReadScalar(v, key, &config->benchmark_full_replay);
    else if (key == "calls") s = ReadCalls(v, &config->calls);
    else if (key == "tls") s = ReadTls(v, &config->tls);
    else if (key == "auth") s = ReadAuth(v, &config->auth);
    else s = core::InvalidArgument("unknown key '" + key + "'");
    // The one place that names the file: the readers above say only which key is wrong.
    if (!s.ok()) return core::InvalidArgument("config " + path + ": " + s.message());
  }
  return core::Status::Ok();
}

core::Status CheckListenAddress(const std::string& what, const std::string& listen) {
  if (!core::PortOf(listen)) {
    return core::InvalidArgument(what + " must be HOST:PORT with a port 1-65535 (or 0 to pick a "
                                 "free one), e.g. 127.0.0.1:50051; got '" + listen + "'");
  }
  return core::Status::Ok();
}

core::Status ValidateConfig(const ServerConfig& config) {
  EXOMAP_RETURN_IF_ERROR(CheckListenAddress("listen address", config.listen));
  if (config.max_message_bytes <= 0 || config.max_message_bytes > (2047ll << 20)) {
    return core::InvalidArgument("max_message_bytes must be between 1 and 2047 MiB");
  }
  const core::UploadLimits& limits = config.upload_limits;
  if (!(limits.max_extent_m > 0) || !(limits.max_path_length_m > 0) ||
      !(limits.max_speed_mps > 0)) {
    return core::InvalidArgument(
        "upload_limits.max_extent_m, max_path_length_m and max_speed_mps must be positive");
  }
  if (config.max_upload_bytes < config.max_message_bytes) {
    return core::InvalidArgument("max_upload_bytes must be at least max_message_bytes");
  }
  if (config.blob_cache_bytes < 0) return core::InvalidArgument("blob_cache_bytes must be >= 0");
  if (config.map_cache_bytes < 0) return core::InvalidArgument("map_cache_bytes must be >= 0");
  if (config.tls.reload_seconds < 1 || config.tls.reload_seconds > 86400) {
    return core::InvalidArgument("tls.reload_seconds must be between 1 and 86400");
  }
  if (config.auth.audit_log_max_bytes < 0 || config.auth.audit_log_keep < 0 ||
      config.auth.audit_log_keep > 100) {
    return core::InvalidArgument(
        "auth.audit_log_max_bytes must be >= 0 (0: never rotate) and auth.audit_log_keep "
        "between 0 and 100");
  }
  if (config.log_format != "text" && config.log_format != "json") {
    return core::InvalidArgument("log_format must be 'text' or 'json'");
  }
  if (config.moved_session_maps != "cast" && config.moved_session_maps != "resample") {
    return core::InvalidArgument("moved_session_maps must be 'cast' or 'resample'");
  }
  if (config.workers < 0 || config.workers > 256) {
    return core::InvalidArgument("workers must be 0 (every core) to 256");
  }
  if (config.background_nice < 0 || config.background_nice > 19) {
    return core::InvalidArgument("background_nice must be between 0 and 19 (0: merges run at the "
                                 "daemon's own priority)");
  }
  if (config.active_sessions < 0) {
    return core::InvalidArgument("active_sessions must be >= 0 (0: every session stays active)");
  }
  if (config.automatic_retries < 0 || config.automatic_retries > 100) {
    return core::InvalidArgument("automatic_retries must be between 0 (never) and 100");
  }
  if (config.shutdown_grace_seconds < 0) {
    return core::InvalidArgument("shutdown_grace_seconds must be >= 0");
  }
  if (!(config.plan_timeout_seconds > 0) || config.plan_timeout_seconds > 600) {
    return core::InvalidArgument("plan_timeout_seconds must be in (0, 600]");
  }
  static const std::set<std::string> kLevels = {"trace", "debug", "info", "warn", "error"};
  if (!kLevels.count(config.log_level)) {
    return core::InvalidArgument("log_level '" + config.log_level +
                                 "' must be one of trace, debug, info, warn, error");
  }
  EXOMAP_RETURN_IF_ERROR(ValidateMergeLimits(config.merge_limits));
  EXOMAP_RETURN_IF_ERROR(ValidateCalls(config.calls));
  return ValidateSecurity(config);
}

}  // namespace exomap::server
