// A motionq-server child process for the tests that need the real binary (server and client
// tests alike): started on 127.0.0.1:0 with the given database, the default codebook, log level
// info and the given flags; its stdout and stderr are collected as it writes them. The
// constructor waits until it reports "listening on HOST:PORT". Failures are GoogleTest
// failures. Destruction kills it (SIGKILL) if it is still running. Not thread-safe.
#ifndef MOTIONQ_TESTS_TESTING_SERVER_PROCESS_H_
#define MOTIONQ_TESTS_TESTING_SERVER_PROCESS_H_

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace motionq::testing {

class ServerProcess {
 public:
  // `flags` come after "--listen 127.0.0.1:0 --db DB_PATH --codebook <the default codebook>
  // --log-level info" (a later flag wins, e.g. "--listen 127.0.0.1:PORT" for a fixed port). With
  // `expect_listening` false the constructor does not wait for the server to listen (for servers
  // expected to refuse to start).
  ServerProcess(const std::string& db_path, const std::vector<std::string>& flags = {},
                bool expect_listening = true);
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  // Empty when the server did not come up (the test has failed then).
  const std::string& address() const { return address_; }
  pid_t pid() const { return pid_; }
  // Everything the server wrote to stdout and stderr so far.
  const std::string& log();
  // Waits until the log holds `text` (true), or until `timeout` passes or the server closes
  // its output (false).
  bool WaitForLog(const std::string& text, std::chrono::milliseconds timeout);

  void Signal(int signal_number);
  // The exit status (128 + signal for a signal), or -1 if it has not exited within `timeout`.
  int WaitForExit(std::chrono::milliseconds timeout);
  // VmRSS of the running server in KiB, from /proc; -1 if unknown.
  long ResidentKib() const;

 private:
  enum class Read { kData, kTimeout, kEnd };
  // Appends what the server writes within `timeout_ms` (0: what is there already) to log_.
  Read ReadSome(int timeout_ms);

  pid_t pid_ = -1;
  int log_fd_ = -1;
  std::string address_;
  std::string log_;
};

}  // namespace motionq::testing

#endif  // MOTIONQ_TESTS_TESTING_SERVER_PROCESS_H_
