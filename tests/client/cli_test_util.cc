#include "tests/client/cli_test_util.h"

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cstdlib>

namespace motionq::client::testing {

CliResult RunCli(const std::vector<std::string>& args,
                 const std::map<std::string, std::string>& env) {
  return ::motionq::testing::RunBinary("motionq", args, env);
}

google::protobuf::Value ParseJson(const std::string& text) {
  google::protobuf::Value value;
  const auto status = google::protobuf::util::JsonStringToMessage(text, &value);
  EXPECT_TRUE(status.ok()) << "not JSON (" << status.ToString() << "):\n" << text;
  return value;
}

const google::protobuf::Value& Member(const google::protobuf::Value& object,
                                      const std::string& key) {
  static const auto* null_value = new google::protobuf::Value();
  const auto& fields = object.struct_value().fields();
  const auto it = fields.find(key);
  return it == fields.end() ? *null_value : it->second;
}

void ExpectMatchesGolden(const std::string& actual, const std::string& name) {
  const std::filesystem::path path =
      std::filesystem::path(MOTIONQ_SOURCE_DIR) / "tests/client/golden" / name;
  const char* update = std::getenv("MOTIONQ_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    WriteFileOrFail(path, actual);
    return;
  }
  ASSERT_TRUE(std::filesystem::exists(path))
      << path << " is missing; run with MOTIONQ_UPDATE_GOLDEN=1 to create it";
  EXPECT_EQ(actual, ReadFileOrFail(path))
      << "differs from " << path << " (MOTIONQ_UPDATE_GOLDEN=1 rewrites it)";
}

}  // namespace motionq::client::testing
