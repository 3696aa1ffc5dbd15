#pragma once
// Real processes for integration tests: an exomapd on a loopback port chosen by the kernel,
// and runs of the `exomap` CLI with captured output.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/temp_dir.h"  // TempDir, the scratch folder

namespace exomap::testing {

// build/bin/<name>, from the EXOMAP_BINARY_DIR the test was built with.
std::filesystem::path BinaryPath(const std::string& name);

// One exomapd process. The destructor kills it if it is still running.
class DaemonProcess {
 public:
  ~DaemonProcess();

  // Starts exomapd with `--store store --listen 127.0.0.1:0` plus extra args and waits for
  // its "listening on HOST:PORT" line. Returns false (with the daemon's stderr in error())
  // when it exits or stays silent for 20 s.
  bool Start(const std::filesystem::path& store, const std::vector<std::string>& extra_args = {});

  // Sends a signal and waits for the process to exit; returns its exit status or -signal.
  int Stop(int signal_number);

  bool running() const { return pid_ > 0; }
  const std::string& address() const { return address_; }
  const std::string& error() const { return error_; }

 private:
  pid_t pid_ = -1;
  std::string address_;
  std::string error_;
  std::filesystem::path log_path_;
};

// The result of running a command to completion.
struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs build/bin/<binary> with args, waits for it, and captures stdout and stderr.
CommandResult RunBinary(const std::string& binary, const std::vector<std::string>& args);

}  // namespace exomap::testing
