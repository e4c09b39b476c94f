#include "tests/testing/files.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include "util/file.h"

namespace motionq::testing {

std::string TestDataPath(std::string_view name) {
  return (std::filesystem::path(MOTIONQ_TEST_DATA_DIR) / name).string();
}

std::string ReadTestData(std::string_view name) { return ReadFileOrFail(TestDataPath(name)); }

std::string ReadFileOrFail(const std::filesystem::path& path) {
  absl::StatusOr<std::string> bytes = ReadFile(path.string());
  if (!bytes.ok()) {
    ADD_FAILURE() << bytes.status();
    return "";
  }
  return *std::move(bytes);
}

void WriteFileOrFail(const std::filesystem::path& path, std::string_view bytes, int mode) {
  const absl::Status written =
      WriteFile(path.string(), absl::string_view(bytes.data(), bytes.size()));
  ASSERT_TRUE(written.ok()) << written;
  if (mode >= 0) {
    ASSERT_EQ(::chmod(path.c_str(), static_cast<mode_t>(mode)), 0) << path;
  }
}

}  // namespace motionq::testing
