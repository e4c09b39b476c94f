// The motionq-server binary as an operator runs it: flags, the "listening on" log line, and a
// graceful shutdown on SIGTERM that lets an in-flight upload finish and closes the database.
#include <fcntl.h>
#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <string>
#include <thread>

#include "server/server_config.h"
#include "storage/motion_store.h"
#include "tests/server/server_test_util.h"

namespace motionq::server::testing {
namespace {

// A motionq-server child process whose stderr is read until it reports its address.
class ServerProcess {
 public:
  explicit ServerProcess(const std::string& db_path) {
    int pipe_fds[2];
    EXPECT_EQ(pipe(pipe_fds), 0);
    pid_ = fork();
    if (pid_ == 0) {
      dup2(pipe_fds[1], STDERR_FILENO);
      close(pipe_fds[0]);
      const std::string binary = std::string(MOTIONQ_BIN_DIR) + "/motionq-server";
      const std::string codebook = DefaultCodebookPath();
      execl(binary.c_str(), binary.c_str(), "--listen", "127.0.0.1:0", "--db", db_path.c_str(),
            "--codebook", codebook.c_str(), "--shutdown-grace-seconds", "10",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    close(pipe_fds[1]);
    stderr_fd_ = pipe_fds[0];
    address_ = WaitForAddress();
  }

  ~ServerProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    close(stderr_fd_);
  }

  const std::string& address() const { return address_; }
  const std::string& log() const { return log_; }
  void Signal(int signal_number) { kill(pid_, signal_number); }

  // The exit status, or -1 if the process has not exited within `timeout`.
  int WaitForExit(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        DrainLog();
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }

 private:
  bool ReadSome(int timeout_ms) {
    pollfd fd{stderr_fd_, POLLIN, 0};
    if (poll(&fd, 1, timeout_ms) <= 0) return false;
    char buffer[4096];
    const ssize_t n = read(stderr_fd_, buffer, sizeof buffer);
    if (n <= 0) return false;
    log_.append(buffer, static_cast<std::size_t>(n));
    return true;
  }

  void DrainLog() {
    while (ReadSome(100)) {
    }
  }

  std::string WaitForAddress() {
    const std::regex listening("listening on (127\\.0\\.0\\.1:[0-9]+)");
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < end) {
      std::smatch match;
      if (std::regex_search(log_, match, listening)) return match[1];
      if (!ReadSome(100) && waitpid(pid_, nullptr, WNOHANG) == pid_) {
        pid_ = -1;
        break;
      }
    }
    ADD_FAILURE() << "motionq-server did not report its address; log:\n" << log_;
    return "";
  }

  pid_t pid_ = -1;
  int stderr_fd_ = -1;
  std::string address_;
  std::string log_;
};

TEST(ServerBinaryTest, SigtermLetsTheInFlightUploadFinishThenExitsCleanly) {
  TempDir dir;
  const std::string db_path = (dir.path() / "motionq.db").string();
  ServerProcess process(db_path);
  ASSERT_FALSE(process.address().empty());
  auto channel = grpc::CreateChannel(process.address(), grpc::InsecureChannelCredentials());
  auto ingest = v1::IngestService::NewStub(channel);
  {
    // Connect first, so the upload below is in flight on the server when SIGTERM arrives.
    grpc::ClientContext context;
    v1::ListClipsResponse listing;
    ASSERT_TRUE(ingest->ListClips(&context, v1::ListClipsRequest(), &listing).ok());
  }

  const std::string amc = ReadTestData("07_01.amc");
  grpc::ClientContext context;
  v1::UploadClipResponse response;
  auto writer = ingest->UploadClip(&context, &response);
  v1::UploadClipRequest request;
  request.mutable_metadata()->set_name("07_01.amc");
  request.mutable_metadata()->set_asf_text(ReadTestData("07.asf"));
  request.mutable_metadata()->set_label("walk");
  ASSERT_TRUE(writer->Write(request));
  request.set_amc_chunk(amc.substr(0, amc.size() / 2));
  ASSERT_TRUE(writer->Write(request));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));

  process.Signal(SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  request.set_amc_chunk(amc.substr(amc.size() / 2));
  EXPECT_TRUE(writer->Write(request));
  writer->WritesDone();
  const grpc::Status status = writer->Finish();
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.frame_count(), 316u);

  EXPECT_EQ(process.WaitForExit(std::chrono::seconds(15)), 0) << process.log();
  EXPECT_NE(process.log().find("shutting down"), std::string::npos) << process.log();
  EXPECT_NE(process.log().find("method=/motionq.v1.IngestService/UploadClip code=OK"),
            std::string::npos)
      << process.log();
  // Patient fields never reach the log.
  EXPECT_EQ(process.log().find("07_01"), std::string::npos) << process.log();
  EXPECT_EQ(process.log().find("walk"), std::string::npos) << process.log();

  // The acknowledged clip is in the file, which opens cleanly.
  auto store = storage::MotionStore::Open(db_path);
  ASSERT_TRUE(store.ok()) << store.status();
  auto stats = (*store)->GetStats();
  ASSERT_TRUE(stats.ok()) << stats.status();
  EXPECT_EQ(stats->clip_count, 1);
  EXPECT_EQ(stats->active_codebook_version, 1);
}

TEST(ServerBinaryTest, BadFlagsExitWithUsage) {
  const std::string binary = std::string(MOTIONQ_BIN_DIR) + "/motionq-server";
  const std::string command = binary + " --max-upload-bytes zero 2>&1";
  FILE* out = popen(command.c_str(), "r");
  ASSERT_NE(out, nullptr);
  std::string text;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, out)) text += buffer;
  const int status = pclose(out);
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(text.find("--max-upload-bytes"), std::string::npos) << text;
  EXPECT_NE(text.find("usage"), std::string::npos) << text;
}

}  // namespace
}  // namespace motionq::server::testing
