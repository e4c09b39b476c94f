#include "tests/server/server_process.h"

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <thread>

#include "server/server_config.h"

namespace motionq::server::testing {

ServerProcess::ServerProcess(const std::string& db_path, const std::vector<std::string>& flags,
                             bool expect_listening) {
  std::vector<std::string> args = {std::string(MOTIONQ_BIN_DIR) + "/motionq-server",
                                   "--listen",
                                   "127.0.0.1:0",
                                   "--db",
                                   db_path,
                                   "--codebook",
                                   DefaultCodebookPath(),
                                   "--log-level",
                                   "info"};
  args.insert(args.end(), flags.begin(), flags.end());
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);

  int pipe_fds[2];
  EXPECT_EQ(pipe(pipe_fds), 0);
  pid_ = fork();
  if (pid_ == 0) {
    dup2(pipe_fds[1], STDERR_FILENO);
    dup2(pipe_fds[1], STDOUT_FILENO);
    close(pipe_fds[0]);
    close(pipe_fds[1]);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(pipe_fds[1]);
  log_fd_ = pipe_fds[0];
  if (!expect_listening) return;

  const std::regex listening("listening on (127\\.0\\.0\\.1:[0-9]+)");
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < end) {
    std::smatch match;
    if (std::regex_search(log_, match, listening)) {
      address_ = match[1];
      return;
    }
    if (!ReadSome(100) && waitpid(pid_, nullptr, WNOHANG) == pid_) {
      pid_ = -1;
      break;
    }
  }
  ADD_FAILURE() << "motionq-server did not report its address; log:\n" << log_;
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (log_fd_ >= 0) close(log_fd_);
}

const std::string& ServerProcess::log() {
  while (ReadSome(0)) {
  }
  return log_;
}

void ServerProcess::Signal(int signal_number) {
  if (pid_ > 0) kill(pid_, signal_number);
}

int ServerProcess::WaitForExit(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (pid_ > 0 && std::chrono::steady_clock::now() < end) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      log();
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    ReadSome(20);  // keep the pipe drained so the server never blocks on its log
  }
  return -1;
}

long ServerProcess::ResidentKib() const {
  std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      long kib = -1;
      status >> kib;
      return kib;
    }
    status.ignore(4096, '\n');
  }
  return -1;
}

bool ServerProcess::ReadSome(int timeout_ms) {
  if (log_fd_ < 0) return false;
  pollfd fd{log_fd_, POLLIN, 0};
  if (poll(&fd, 1, timeout_ms) <= 0) return false;
  char buffer[4096];
  const ssize_t n = read(log_fd_, buffer, sizeof buffer);
  if (n <= 0) return false;
  log_.append(buffer, static_cast<std::size_t>(n));
  return true;
}

}  // namespace motionq::server::testing
