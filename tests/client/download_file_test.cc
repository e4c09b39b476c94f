// DownloadFile: only a complete, verified download replaces the file at its path.
#include "client/download_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/client/cli_test_util.h"

namespace motionq::client {
namespace {

using testing::ReadFileOrFail;
using testing::TempDir;

// SHA-256("hello world").
constexpr char kHelloSha256[] = "b94d27b9934d3e08a52e52d7da7dabfac484efe37a5380ee9088f7ace2efcde9";

TEST(DownloadFileTest, VerifiedDownloadReplacesTheFile) {
  TempDir dir;
  const std::string path = (dir.path() / "out.bin").string();
  std::ofstream(path) << "old";
  auto file = DownloadFile::Create(path);
  ASSERT_TRUE(file.ok()) << file.status();
  ASSERT_TRUE(file->Append("hello ").ok());
  EXPECT_EQ(ReadFileOrFail(path), "old");  // nothing replaced before the commit
  ASSERT_TRUE(file->Append("world").ok());
  EXPECT_EQ(file->size(), 11u);
  ASSERT_TRUE(file->Commit(11, kHelloSha256).ok());
  EXPECT_EQ(ReadFileOrFail(path), "hello world");
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  EXPECT_EQ(file->Commit(11, kHelloSha256).code(), absl::StatusCode::kFailedPrecondition);
}

TEST(DownloadFileTest, SizeOrDigestMismatchIsDataLossAndChangesNothing) {
  TempDir dir;
  const std::string path = (dir.path() / "out.bin").string();
  std::ofstream(path) << "old";
  {
    auto file = DownloadFile::Create(path);
    ASSERT_TRUE(file.ok());
    ASSERT_TRUE(file->Append("hello world").ok());
    absl::Status status = file->Commit(12, kHelloSha256);
    EXPECT_EQ(status.code(), absl::StatusCode::kDataLoss);
    EXPECT_NE(status.message().find("announced 12"), absl::string_view::npos) << status;
  }
  {
    auto file = DownloadFile::Create(path);
    ASSERT_TRUE(file.ok());
    ASSERT_TRUE(file->Append("hello world!").ok());
    EXPECT_EQ(file->Commit(12, kHelloSha256).code(), absl::StatusCode::kDataLoss);
  }
  {
    auto file = DownloadFile::Create(path);  // abandoned without a commit
    ASSERT_TRUE(file.ok());
    ASSERT_TRUE(file->Append("partial").ok());
  }
  EXPECT_EQ(ReadFileOrFail(path), "old");
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

TEST(DownloadFileTest, UnwritableFolderNamesThePath) {
  TempDir dir;
  auto file = DownloadFile::Create((dir.path() / "missing" / "out.bin").string());
  EXPECT_EQ(file.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(file.status().message().find("missing/out.bin.partial"), absl::string_view::npos);
}

}  // namespace
}  // namespace motionq::client
