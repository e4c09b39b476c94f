#include "util/file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <vector>

namespace motionq {
namespace {

class FileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("util_file_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
};

TEST_F(FileTest, WritesAndReadsBackEveryByte) {
  std::string bytes(3 * kFileChunkBytes + 17, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 7);
  ASSERT_TRUE(WriteFile(Path("a.bin"), bytes).ok());
  absl::StatusOr<std::string> read = ReadFile(Path("a.bin"));
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(*read, bytes);

  // A second write replaces the contents.
  ASSERT_TRUE(WriteFile(Path("a.bin"), "short").ok());
  EXPECT_EQ(*ReadFile(Path("a.bin")), "short");
}

TEST_F(FileTest, ChunksCoverTheFileInOrderAndAnErrorStopsThem) {
  const std::string bytes(2 * kFileChunkBytes + 5, 'x');
  ASSERT_TRUE(WriteFile(Path("b.txt"), bytes).ok());
  std::vector<std::size_t> sizes;
  ASSERT_TRUE(ForEachFileChunk(Path("b.txt"), [&](std::string_view chunk) {
                sizes.push_back(chunk.size());
                return absl::OkStatus();
              }).ok());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{kFileChunkBytes, kFileChunkBytes, 5}));

  int calls = 0;
  const absl::Status stopped = ForEachFileChunk(Path("b.txt"), [&](std::string_view) {
    ++calls;
    return absl::CancelledError("enough");
  });
  EXPECT_EQ(stopped, absl::CancelledError("enough"));
  EXPECT_EQ(calls, 1);
}

TEST_F(FileTest, ErrorsNameThePathAndCarryTheRightCode) {
  const absl::StatusOr<std::string> missing = ReadFile(Path("missing"));
  EXPECT_TRUE(absl::IsNotFound(missing.status())) << missing.status();
  EXPECT_NE(missing.status().message().find(Path("missing")), std::string::npos);

  ASSERT_TRUE(WriteFile(Path("big"), std::string(100, 'y')).ok());
  const absl::StatusOr<std::string> too_big = ReadFile(Path("big"), 99);
  EXPECT_TRUE(absl::IsResourceExhausted(too_big.status())) << too_big.status();
  EXPECT_EQ(*ReadFile(Path("big"), 100), std::string(100, 'y'));

  const absl::Status no_folder = WriteFile(Path("no/such/folder/file"), "x");
  EXPECT_TRUE(absl::IsNotFound(no_folder)) << no_folder;
  EXPECT_NE(no_folder.message().find("no/such/folder/file"), std::string::npos);
}

TEST_F(FileTest, AFileThatMayNotBeReadIsPermissionDenied) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads every file";
  ASSERT_TRUE(WriteFile(Path("secret"), "x").ok());
  ASSERT_EQ(::chmod(Path("secret").c_str(), 0), 0);
  EXPECT_TRUE(absl::IsPermissionDenied(ReadFile(Path("secret")).status()));
}

}  // namespace
}  // namespace motionq
