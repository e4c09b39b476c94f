// Helpers for the client tests: running the real `motionq` binary against a real motionq-server
// child process (tests/testing/server_process.h) and parsing its JSON output.
//
// Failures are reported as GoogleTest failures; nothing throws. Not thread-safe.
#ifndef MOTIONQ_TESTS_CLIENT_CLI_TEST_UTIL_H_
#define MOTIONQ_TESTS_CLIENT_CLI_TEST_UTIL_H_

#include <google/protobuf/struct.pb.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tests/testing/files.h"
#include "tests/testing/server_process.h"
#include "tests/testing/subprocess.h"
#include "tests/testing/temp_dir.h"

namespace motionq::client::testing {

using ::motionq::testing::LoopbackListener;
using ::motionq::testing::PickFreePort;
using ::motionq::testing::ReadFileOrFail;
using ::motionq::testing::ServerProcess;
using ::motionq::testing::TempDir;
using ::motionq::testing::TestDataPath;
using ::motionq::testing::WriteFileOrFail;
using CliResult = ::motionq::testing::ProcessResult;

// Runs the motionq binary with `args` and extra environment variables (testing::RunBinary).
CliResult RunCli(const std::vector<std::string>& args,
                 const std::map<std::string, std::string>& env = {});

// Parses `text` as JSON (with protobuf's JSON parser); a test failure if it is not JSON.
google::protobuf::Value ParseJson(const std::string& text);

// The member `key` of a JSON object value (a null Value if absent).
const google::protobuf::Value& Member(const google::protobuf::Value& object,
                                      const std::string& key);

// Compares `actual` with tests/client/golden/`name`; with MOTIONQ_UPDATE_GOLDEN=1 set, writes
// it instead.
void ExpectMatchesGolden(const std::string& actual, const std::string& name);

}  // namespace motionq::client::testing

#endif  // MOTIONQ_TESTS_CLIENT_CLI_TEST_UTIL_H_
