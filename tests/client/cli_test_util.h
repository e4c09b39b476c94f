// Helpers for the client tests: running the real `motionq` binary against a real motionq-server
// child process (tests/server/server_process.h) and parsing its JSON output.
//
// Failures are reported as GoogleTest failures; nothing throws. Not thread-safe.
#ifndef MOTIONQ_TESTS_CLIENT_CLI_TEST_UTIL_H_
#define MOTIONQ_TESTS_CLIENT_CLI_TEST_UTIL_H_

#include <google/protobuf/struct.pb.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tests/server/server_process.h"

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

// The real motionq-server as a child process (shared with the server tests).
using ::motionq::server::testing::ServerProcess;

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
