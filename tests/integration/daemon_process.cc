#include "tests/integration/daemon_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>

namespace exomap::testing {
namespace {

std::vector<char*> Argv(const std::string& program, const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return argv;
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

std::filesystem::path BinaryPath(const std::string& name) {
  return std::filesystem::path(EXOMAP_BINARY_DIR) / "bin" / name;
}

DaemonProcess::~DaemonProcess() {
  if (pid_ > 0) Stop(SIGKILL);
}

bool DaemonProcess::Start(const std::filesystem::path& store,
                          const std::vector<std::string>& extra_args) {
  int out_pipe[2];
  if (pipe(out_pipe) != 0) return false;
  log_path_ = store.string() + ".exomapd.log";
  std::vector<std::string> args = {"--store", store.string(), "--listen", "127.0.0.1:0"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  const std::string program = BinaryPath("exomapd").string();
  pid_ = fork();
  if (pid_ == 0) {
    dup2(out_pipe[1], STDOUT_FILENO);
    int log = open(log_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    dup2(log, STDERR_FILENO);
    close(out_pipe[0]);
    close(out_pipe[1]);
    std::vector<char*> argv = Argv(program, args);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  close(out_pipe[1]);
  std::string line;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline && line.find('\n') == std::string::npos) {
    pollfd fd{out_pipe[0], POLLIN, 0};
    if (poll(&fd, 1, 200) <= 0) continue;
    char c[256];
    ssize_t n = read(out_pipe[0], c, sizeof(c));
    if (n <= 0) break;
    line.append(c, n);
  }
  close(out_pipe[0]);
  const std::string prefix = "listening on ";
  if (line.rfind(prefix, 0) != 0) {
    Stop(SIGKILL);
    error_ = "exomapd did not report its port; stdout: '" + line + "'; stderr: " +
             ReadFile(log_path_);
    return false;
  }
  address_ = line.substr(prefix.size(), line.find('\n') - prefix.size());
  return true;
}

int DaemonProcess::Stop(int signal_number) {
  if (pid_ <= 0) return -1;
  kill(pid_, signal_number);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return -WTERMSIG(status);
}

CommandResult RunBinary(const std::string& binary, const std::vector<std::string>& args) {
  TempDir dir;
  const std::filesystem::path out_path = dir.path() / "out", err_path = dir.path() / "err";
  const std::string program = BinaryPath(binary).string();
  pid_t pid = fork();
  if (pid == 0) {
    int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    std::vector<char*> argv = Argv(program, args);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  result.out = ReadFile(out_path);
  result.err = ReadFile(err_path);
  return result;
}

}  // namespace exomap::testing
