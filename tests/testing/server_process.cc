#include "tests/testing/server_process.h"

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <regex>

namespace motionq::testing {
namespace {

using Clock = std::chrono::steady_clock;

// Milliseconds from now until `end` (0 once it has passed), for poll().
int MillisecondsUntil(Clock::time_point end) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
  return static_cast<int>(std::max<std::chrono::milliseconds::rep>(left.count(), 0));
}

}  // namespace

ServerProcess::ServerProcess(const std::string& db_path, const std::vector<std::string>& flags,
                             bool expect_listening) {
  std::vector<std::string> args = {std::string(MOTIONQ_BIN_DIR) + "/motionq-server",
                                   "--listen",
                                   "127.0.0.1:0",
                                   "--db",
                                   db_path,
                                   "--codebook",
                                   MOTIONQ_DEFAULT_CODEBOOK,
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
  const Clock::time_point end = Clock::now() + std::chrono::seconds(60);
  while (true) {
    std::smatch match;
    if (std::regex_search(log_, match, listening)) {
      address_ = match[1];
      return;
    }
    if (Clock::now() >= end || ReadSome(MillisecondsUntil(end)) == Read::kEnd) break;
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
  while (ReadSome(0) == Read::kData) {
  }
  return log_;
}

bool ServerProcess::WaitForLog(const std::string& text, std::chrono::milliseconds timeout) {
  const Clock::time_point end = Clock::now() + timeout;
  while (log_.find(text) == std::string::npos) {
    if (Clock::now() >= end || ReadSome(MillisecondsUntil(end)) == Read::kEnd) {
      return log().find(text) != std::string::npos;
    }
  }
  return true;
}

void ServerProcess::Signal(int signal_number) {
  if (pid_ > 0) kill(pid_, signal_number);
}

int ServerProcess::WaitForExit(std::chrono::milliseconds timeout) {
  if (pid_ <= 0) return -1;
  // The server's output ends when it exits; reading it also keeps the pipe drained, so the
  // server never blocks on its log meanwhile.
  const Clock::time_point end = Clock::now() + timeout;
  while (ReadSome(MillisecondsUntil(end)) != Read::kEnd) {
    if (Clock::now() >= end) return -1;
  }
  int status = 0;
  if (waitpid(pid_, &status, 0) != pid_) return -1;
  pid_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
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

ServerProcess::Read ServerProcess::ReadSome(int timeout_ms) {
  if (log_fd_ < 0) return Read::kEnd;
  pollfd fd{log_fd_, POLLIN, 0};
  const int ready = poll(&fd, 1, timeout_ms);
  if (ready < 0) return errno == EINTR ? Read::kTimeout : Read::kEnd;
  if (ready == 0) return Read::kTimeout;
  char buffer[4096];
  const ssize_t n = read(log_fd_, buffer, sizeof buffer);
  if (n <= 0) {
    close(log_fd_);
    log_fd_ = -1;
    return Read::kEnd;
  }
  log_.append(buffer, static_cast<std::size_t>(n));
  return Read::kData;
}

}  // namespace motionq::testing
