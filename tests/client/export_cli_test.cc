// export, export-dir and backup through the real motionq binary against real motionq-server
// child processes: byte-identical clips, a folder that upload-dir stores again with the same
// metadata, a backup another server serves, and the 151 CMU clips checked by SHA-256.
#include <gtest/gtest.h>
#include <openssl/sha.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "tests/client/cli_test_util.h"

namespace motionq::client::testing {
namespace {

using google::protobuf::Value;

std::vector<std::string> With(std::vector<std::string> args, const std::string& server) {
  args.insert(args.end(), {"--server", server});
  return args;
}

Value RunJson(std::vector<std::string> args, const std::string& server) {
  args.push_back("--json");
  const CliResult result = RunCli(With(std::move(args), server));
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return ParseJson(result.out);
}

std::string Sha256Hex(const std::string& bytes) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), digest);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned char byte : digest) hex += {kHex[byte >> 4], kHex[byte & 0xf]};
  return hex;
}

// Every clip of `list --json`, by name, without the fields a new database assigns (id,
// skeleton id, creation time).
std::map<std::string, std::string> ClipsByName(const std::string& server) {
  std::map<std::string, std::string> clips;
  const Value listing = RunJson({"list", "--limit", "0"}, server);
  for (const Value& clip : Member(listing, "clips").list_value().values()) {
    Value kept = clip;
    auto& fields = *kept.mutable_struct_value()->mutable_fields();
    for (const char* assigned : {"id", "skeleton_id", "created_at"}) fields.erase(assigned);
    clips[Member(clip, "name").string_value()] = kept.DebugString();
  }
  return clips;
}

// Sample clips with every labels column in use: a 60 fps clip, an empty and a custom subject,
// tags with '=' in a value and an empty value, and one clip with no line at all.
constexpr char kLabels[] =
    "07_01.amc\twalk\t\t\t\tsession=week 3\tnote=a=b\n"
    "09_01.amc\trun\t09.asf\t60\tpatient-17\n"
    "131_07.amc\tjump\t131.asf\t120\t\tempty=\n"
    "141_01.amc\trun\t07.asf\n";

class ExportCliTest : public ::testing::Test {
 protected:
  ExportCliTest() : server_(dir_.path() / "a.db") {
    const std::filesystem::path clips = dir_.path() / "clips";
    std::filesystem::create_directories(clips);
    for (const char* name : {"07.asf", "07_01.amc", "09.asf", "09_01.amc", "131.asf", "131_07.amc",
                             "141_01.amc", "16.asf", "16_35.amc"}) {
      std::filesystem::copy_file(TestDataPath(name), clips / name);
    }
    std::ofstream(dir_.path() / "labels.tsv") << kLabels;
    const CliResult uploaded = RunCli(
        With({"upload-dir", clips.string(), "--labels", (dir_.path() / "labels.tsv").string(),
              "--tag", "site=clinic", "--tag", "session=week 1"},
             server_.address()));
    EXPECT_EQ(uploaded.exit_code, 0) << uploaded.out << uploaded.err;
  }

  TempDir dir_;
  ServerProcess server_;
};

TEST_F(ExportCliTest, LabelsColumnsReachTheServer) {
  const std::map<std::string, std::string> clips = ClipsByName(server_.address());
  ASSERT_EQ(clips.size(), 5u);
  const Value listing = RunJson({"list"}, server_.address());
  std::map<std::string, Value> by_name;
  for (const Value& clip : Member(listing, "clips").list_value().values()) {
    by_name[Member(clip, "name").string_value()] = clip;
  }
  EXPECT_EQ(Member(by_name["09_01.amc"], "fps").number_value(), 60);
  EXPECT_EQ(Member(by_name["09_01.amc"], "subject").string_value(), "patient-17");
  EXPECT_EQ(Member(by_name["131_07.amc"], "subject").string_value(), "");
  EXPECT_EQ(Member(by_name["16_35.amc"], "subject").string_value(), "16");  // no line: NN
  const Value& tags = Member(by_name["07_01.amc"], "tags");
  EXPECT_EQ(Member(tags, "session").string_value(), "week 3");  // the clip's own wins
  EXPECT_EQ(Member(tags, "note").string_value(), "a=b");
  EXPECT_EQ(Member(tags, "site").string_value(), "clinic");
  EXPECT_EQ(Member(Member(by_name["131_07.amc"], "tags"), "empty").string_value(), "");
}

TEST_F(ExportCliTest, ExportDirThenUploadDirStoresTheSameClipsElsewhere) {
  const std::filesystem::path out = dir_.path() / "export";
  const Value exported = RunJson({"export-dir", out.string()}, server_.address());
  EXPECT_EQ(Member(exported, "clips").number_value(), 5);
  EXPECT_EQ(Member(exported, "exported").list_value().values_size(), 5);
  EXPECT_EQ(Member(exported, "failed").list_value().values_size(), 0);
  EXPECT_EQ(Member(exported, "skeletons").number_value(), 4);
  for (const char* name : {"07_01.amc", "09_01.amc", "131_07.amc", "141_01.amc", "16_35.amc"}) {
    EXPECT_EQ(ReadFileOrFail(out / name), ReadFileOrFail(TestDataPath(name))) << name;
  }
  // Patient data: the folder and every file in it are the owner's only.
  using std::filesystem::perms;
  EXPECT_EQ(std::filesystem::status(out).permissions() & perms::all, perms::owner_all);
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    EXPECT_EQ(entry.status().permissions() & perms::all, perms::owner_read | perms::owner_write)
        << entry.path();
  }
  EXPECT_TRUE(std::filesystem::exists(out / "labels.tsv"));

  ServerProcess other(dir_.path() / "b.db");
  const CliResult uploaded = RunCli(With(
      {"upload-dir", out.string(), "--labels", (out / "labels.tsv").string()}, other.address()));
  ASSERT_EQ(uploaded.exit_code, 0) << uploaded.out << uploaded.err;
  // Names, labels, subjects, tags, frame rates, frames, windows and histograms all agree.
  EXPECT_EQ(ClipsByName(other.address()), ClipsByName(server_.address()));

  // The folder must be new or empty: nothing is written over an earlier export.
  const CliResult again = RunCli(With({"export-dir", out.string()}, server_.address()));
  EXPECT_EQ(again.exit_code, 19) << again.err;  // 10 + FAILED_PRECONDITION
  EXPECT_NE(again.err.find("not empty"), std::string::npos) << again.err;
}

TEST_F(ExportCliTest, ExportWritesOneClipAndMissingOnesExitWithTheirCode) {
  const std::filesystem::path file = dir_.path() / "one.amc";
  const Value exported = RunJson({"export", "3", "--out", file.string()}, server_.address());
  const std::string name = Member(exported, "name").string_value();
  EXPECT_EQ(ReadFileOrFail(file), ReadFileOrFail(TestDataPath(name)));
  EXPECT_EQ(Member(exported, "sha256").string_value(),
            Sha256Hex(ReadFileOrFail(TestDataPath(name))));
  EXPECT_EQ(Member(exported, "bytes").number_value(), std::filesystem::file_size(file));

  const CliResult text = RunCli(With({"export", "3", "--out", file.string()}, server_.address()));
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("clip 3 (" + name + ") written to " + file.string()), std::string::npos)
      << text.out;

  const CliResult missing =
      RunCli(With({"export", "99", "--out", file.string()}, server_.address()));
  EXPECT_EQ(missing.exit_code, 15) << missing.err;                      // 10 + NOT_FOUND
  EXPECT_EQ(ReadFileOrFail(file), ReadFileOrFail(TestDataPath(name)));  // left as it was
}

TEST_F(ExportCliTest, ExportAsBvhWritesAFileThatUploadsAndFindsItsAmc) {
  const std::filesystem::path file = dir_.path() / "one.bvh";
  const Value exported =
      RunJson({"export", "3", "--format", "bvh", "--out", file.string()}, server_.address());
  EXPECT_EQ(Member(exported, "format").string_value(), "bvh");
  const std::string name = Member(exported, "name").string_value();
  EXPECT_EQ(ReadFileOrFail(file).substr(0, 15), "HIERARCHY\nROOT ");
  const Value search = RunJson({"search", "--bvh", file.string(), "-k", "1"}, server_.address());
  const Value& hit = Member(search, "hits").list_value().values(0);
  EXPECT_EQ(Member(hit, "name").string_value(), name);
  // A BVH upload comes back as stored.
  const Value uploaded = RunJson({"upload", "--bvh", file.string()}, server_.address());
  const std::string id = absl::StrCat(Member(uploaded, "id").number_value());
  const std::filesystem::path back = dir_.path() / "back.bvh";
  RunJson({"export", id, "--out", back.string()}, server_.address());
  EXPECT_EQ(ReadFileOrFail(back), ReadFileOrFail(file));
  EXPECT_EQ(
      RunCli(With({"export", "3", "--format", "c3d", "--out", "x"}, server_.address())).exit_code,
      2);
}

TEST_F(ExportCliTest, BackupWritesADatabaseAnotherServerServes) {
  const std::filesystem::path copy = dir_.path() / "backup.db";
  const Value backup = RunJson({"backup", "--out", copy.string()}, server_.address());
  EXPECT_EQ(Member(backup, "clips").number_value(), 5);
  EXPECT_EQ(Member(backup, "bytes").number_value(), std::filesystem::file_size(copy));
  ServerProcess restored(copy);
  EXPECT_EQ(ClipsByName(restored.address()), ClipsByName(server_.address()));
}

// All 151 CMU clips of the shared data, when present: uploaded with upload-dir, written back
// with export-dir, every file's SHA-256 equal to its source's.
TEST(ExportCmuTest, EveryCmuClipComesBackByteIdentical) {
  const std::filesystem::path cmu = std::filesystem::path(MOTIONQ_SHARED_DATA_DIR) / "cmu";
  if (!std::filesystem::exists(cmu / "01_01.amc")) GTEST_SKIP() << "no shared CMU data";
  TempDir dir;
  // Subjects without an ASF of their own (08, 141) read with 07's: CMU skeletons share a layout.
  std::string labels;
  std::vector<std::filesystem::path> clips;
  for (const auto& entry : std::filesystem::directory_iterator(cmu)) {
    if (entry.path().extension() != ".amc") continue;
    clips.push_back(entry.path());
    const std::string name = entry.path().filename().string();
    const std::string subject = name.substr(0, name.find('_'));
    const std::string asf =
        std::filesystem::exists(cmu / (subject + ".asf")) ? subject + ".asf" : "07.asf";
    labels += name + "\tcmu\t" + asf + "\n";
  }
  ASSERT_EQ(clips.size(), 151u);
  std::ofstream(dir.path() / "labels.tsv") << labels;
  // 164 MB of uploads, each committed with an fsync: on tmpfs when there is one, so that the
  // test measures the bytes, not the disk.
  const std::filesystem::path shm = "/dev/shm";
  const std::filesystem::path db_dir =
      std::filesystem::is_directory(shm) ? shm / dir.path().filename() : dir.path();
  std::filesystem::create_directories(db_dir);
  ServerProcess server(db_dir / "motionq.db");
  const CliResult uploaded =
      RunCli(With({"upload-dir", cmu.string(), "--labels", (dir.path() / "labels.tsv").string()},
                  server.address()));
  ASSERT_EQ(uploaded.exit_code, 0) << uploaded.err;
  const std::filesystem::path out = dir.path() / "export";
  const CliResult exported = RunCli(With({"export-dir", out.string()}, server.address()));
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  for (const std::filesystem::path& clip : clips) {
    EXPECT_EQ(Sha256Hex(ReadFileOrFail(out / clip.filename())), Sha256Hex(ReadFileOrFail(clip)))
        << clip;
  }
  std::filesystem::remove_all(db_dir);
}

}  // namespace
}  // namespace motionq::client::testing
