// exomapd: the exomap map server. Runs with no configuration at all; see deploy/exomapd.yaml.

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>

#include "server/config.h"
#include "server/json_log_format.h"
#include "server/server.h"

// jemalloc (linked into exomapd) reads its options from this symbol. Freed pages are kept
// for ten seconds, large allocations included (oversize_threshold:0), so that work done
// again and again reuses them: SIFT's image pyramids faulted in afresh for every keyframe
// made extraction twice as slow with a one-second decay. A background thread returns them
// after that, and the merge worker purges them at once when its queue runs empty
// (ReleaseFreedMemory), so an idle daemon holds what it uses.
extern "C" const char* malloc_conf =
    "background_thread:true,dirty_decay_ms:10000,muzzy_decay_ms:0,oversize_threshold:0";

namespace {

using exomap::server::ServerConfig;

// Blocks SIGINT, SIGTERM and SIGHUP in every thread; a dedicated thread waits for them.
sigset_t BlockSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

// A usage error as one line on stderr, "exomapd: <message> (see `exomapd --help`)"; --help
// and --version print to stdout. Returns the exit status: 0 for those two, else 2.
int ExitOnParseError(CLI::App& app, const CLI::ParseError& e) {
  if (e.get_exit_code() == 0) return app.exit(e);
  std::string message = e.what();
  for (char& c : message) {
    if (c == '\n') c = ' ';
  }
  std::cerr << "exomapd: " << message << " (see `exomapd --help`)\n";
  return 2;
}

// Logs go to stderr: coloured text lines, or one JSON object a line (format "json").
void SetUpLogging(const std::string& level, const std::string& format) {
  auto logger = format == "json" ? spdlog::stderr_logger_mt("exomapd")
                                 : spdlog::stderr_color_mt("exomapd");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(level));
  if (format == "json") {
    spdlog::set_formatter(exomap::server::JsonLogFormatter());
  } else {
    spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"exomapd: lifelong map server for self-balancing exoskeletons"};
  std::string config_path, store, listen, log_level, log_format;
  app.add_option("--config", config_path, "YAML config file (see deploy/exomapd.yaml)");
  app.add_option("--store", store, "SQLite store file (default: " +
                                       exomap::server::DefaultStorePath() + ")");
  app.add_option("--listen", listen, "HOST:PORT to listen on (default 127.0.0.1:50051; port 0 "
                                     "picks a free one)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn or error");
  app.add_option("--log-format", log_format, "text (default) or json (one object a line)");
  app.set_version_flag("--version", "exomapd " EXOMAP_VERSION);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return ExitOnParseError(app, e);
  }
  if (!listen.empty()) {
    if (exomap::core::Status valid = exomap::server::CheckListenAddress("--listen", listen);
        !valid.ok()) {
      std::cerr << "exomapd: " << valid.message() << "\n";
      return 2;
    }
  }

  ServerConfig config;
  if (!config_path.empty()) {
    exomap::core::Status loaded = exomap::server::LoadConfigFile(config_path, &config);
    if (!loaded.ok()) {
      std::cerr << "exomapd: " << loaded.message() << "\n";
      return 2;
    }
  }
  if (!store.empty()) config.store_path = store;
  if (!listen.empty()) config.listen = listen;
  if (!log_level.empty()) config.log_level = log_level;
  if (!log_format.empty()) config.log_format = log_format;
  if (exomap::core::Status valid = exomap::server::ValidateConfig(config); !valid.ok()) {
    std::cerr << "exomapd: " << valid.message() << "\n";
    return 2;
  }
  SetUpLogging(config.log_level, config.log_format);

  sigset_t signals = BlockSignals();
  auto server = exomap::server::ExomapServer::Start(config);
  if (!server.ok()) {
    spdlog::critical("cannot start: {}", server.status().message());
    return 1;
  }
  // One line on stdout that scripts and tests read to learn the port.
  std::printf("listening on %s\n", (*server)->address().c_str());
  std::fflush(stdout);
  spdlog::info("listening on {}", (*server)->address());

  // SIGHUP re-reads the tokens file; SIGINT or SIGTERM shuts down.
  std::thread signal_waiter([&] {
    int signal_number = 0;
    while (sigwait(&signals, &signal_number) == 0 && signal_number == SIGHUP) {
      (*server)->ReloadTokens();
    }
    spdlog::info("received signal {}", signal_number);
    (*server)->Shutdown();
  });
  (*server)->Wait();
  signal_waiter.join();
  return 0;
}
