// Running the built binaries (MOTIONQ_BIN_DIR) as child processes, for the tests of the command
// lines. Failures to start one are GoogleTest failures. Not thread-safe.
#ifndef MOTIONQ_TESTS_TESTING_SUBPROCESS_H_
#define MOTIONQ_TESTS_TESTING_SUBPROCESS_H_

#include <sys/types.h>

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace motionq::testing {

struct ProcessResult {
  int exit_code = -1;  // 128 + signal for a process a signal ended
  std::string out;
  std::string err;
};

// Runs MOTIONQ_BIN_DIR/`binary` with `args` until it exits. Its stdin is /dev/null (so its
// stdout is never a terminal); its environment is the test's without any MOTIONQ_* variable,
// plus `env`.
ProcessResult RunBinary(const std::string& binary, const std::vector<std::string>& args,
                        const std::map<std::string, std::string>& env = {});

// Waits for the child `pid` to exit: its exit status (128 + signal for a signal), or -1 if it
// has not exited within `timeout` (it is then left running).
int WaitForChild(pid_t pid, std::chrono::milliseconds timeout);

// A loopback port that was free a moment ago (bound to 0, then released).
int PickFreePort();

// A TCP socket listening on 127.0.0.1 at a port the OS chose, for clients to meet a peer that
// accepts connections (the kernel does, into the backlog) but never speaks gRPC. Closed on
// destruction or by Close. A failure to listen is a test failure (fd() is then -1).
class LoopbackListener {
 public:
  explicit LoopbackListener(int backlog = 16);
  ~LoopbackListener();
  LoopbackListener(const LoopbackListener&) = delete;
  LoopbackListener& operator=(const LoopbackListener&) = delete;

  int fd() const { return fd_; }
  // "127.0.0.1:PORT".
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  void Close();

 private:
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace motionq::testing

#endif  // MOTIONQ_TESTS_TESTING_SUBPROCESS_H_
