// Helpers for the client tests: a real motionq-server child process on a loopback port with a
// fresh database, running the real `motionq` binary, and parsing its JSON output.
//
// Failures are reported as GoogleTest failures; nothing throws. Not thread-safe.
#ifndef MOTIONQ_TESTS_CLIENT_CLI_TEST_UTIL_H_
#define MOTIONQ_TESTS_CLIENT_CLI_TEST_UTIL_H_

#include <google/protobuf/struct.pb.h>
#include <sys/types.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace motionq::client::testing {

// A fresh folder under the system temp dir, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// motionq-server (MOTIONQ_BIN_DIR) on 127.0.0.1:`port` (0: any free port) with the database
// `db_path` and `extra_args`; the constructor returns once the server logged its address (or
// failed: then address() is empty and a test failure is recorded). SIGKILLed on destruction.
class ServerProcess {
 public:
  explicit ServerProcess(const std::filesystem::path& db_path, int port = 0,
                         const std::vector<std::string>& extra_args = {});
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  const std::string& address() const { return address_; }
  const std::string& log() const { return log_; }

 private:
  bool ReadLog(int timeout_ms);

  pid_t pid_ = -1;
  int log_fd_ = -1;
  std::string address_;
  std::string log_;
};

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs MOTIONQ_BIN_DIR/motionq with `args` and extra environment variables; stdin is
// /dev/null, so stdout is never a terminal.
CliResult RunCli(const std::vector<std::string>& args,
                 const std::map<std::string, std::string>& env = {});

// Parses `text` as JSON (with protobuf's JSON parser); a test failure if it is not JSON.
google::protobuf::Value ParseJson(const std::string& text);

// The member `key` of a JSON object value (a null Value if absent).
const google::protobuf::Value& Member(const google::protobuf::Value& object,
                                      const std::string& key);

// A port that was free a moment ago (bound to 0, then released).
int PickFreePort();

std::string TestDataPath(const std::string& name);
std::string ReadFile(const std::filesystem::path& path);

// Compares `actual` with tests/client/golden/`name`; with MOTIONQ_UPDATE_GOLDEN=1 set, writes
// it instead.
void ExpectMatchesGolden(const std::string& actual, const std::string& name);

}  // namespace motionq::client::testing

#endif  // MOTIONQ_TESTS_CLIENT_CLI_TEST_UTIL_H_
