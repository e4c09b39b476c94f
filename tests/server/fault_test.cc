// Faults, bounded and on loopback: the server killed with SIGKILL in the middle of concurrent
// uploads keeps every acknowledged clip and nothing half-written; a client that stalls or
// disconnects mid-upload leaves nothing behind and blocks nobody.
#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "motionq/v1/admin.grpc.pb.h"
#include "motionq/v1/ingest.grpc.pb.h"
#include "motionq/v1/query.grpc.pb.h"
#include "storage/motion_store.h"
#include "tests/server/server_test_util.h"
#include "tests/testing/server_process.h"

namespace motionq::server::testing {
namespace {

using Clock = std::chrono::steady_clock;

struct Acknowledged {
  std::int64_t id;
  std::string name;
  std::uint32_t frames;
};

std::int64_t RegisterSkeleton(v1::IngestService::Stub& ingest) {
  grpc::ClientContext context;
  v1::RegisterSkeletonRequest request;
  request.set_asf_text(ReadTestData("07.asf"));
  v1::RegisterSkeletonResponse response;
  const grpc::Status status = ingest.RegisterSkeleton(&context, request, &response);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return response.skeleton_id();
}

// A whole clip's run-length symbol sequence covers all its windows.
std::uint32_t WindowsInRuns(const v1::GetClipResponse& clip) {
  std::uint32_t windows = 0;
  for (const v1::SymbolRun& run : clip.symbols()) windows += run.length();
  return windows;
}

std::vector<v1::ClipSummary> ListAll(v1::IngestService::Stub& ingest) {
  std::vector<v1::ClipSummary> clips;
  v1::ListClipsRequest request;
  request.set_page_size(1000);
  do {
    grpc::ClientContext context;
    v1::ListClipsResponse page;
    const grpc::Status status = ingest.ListClips(&context, request, &page);
    EXPECT_TRUE(status.ok()) << status.error_message();
    if (!status.ok()) break;
    clips.insert(clips.end(), page.clips().begin(), page.clips().end());
    request.set_page_token(page.next_page_token());
  } while (!request.page_token().empty());
  return clips;
}

TEST(FaultTest, SigkillMidUploadsKeepsEveryAcknowledgedClipAndNothingHalfWritten) {
  TempDir dir;
  const std::string db_path = (dir.path() / "motionq.db").string();
  const std::string amc = ReadTestData("141_01.amc");  // 74 frames, 57 kB
  constexpr std::uint32_t kFrames = 74;
  constexpr int kThreads = 4;
  constexpr int kAcknowledgedBeforeKill = 12;

  std::vector<Acknowledged> acknowledged;
  std::mutex mutex;
  std::condition_variable acknowledgement;
  std::atomic<int> attempted{0};
  {
    ServerProcess server(db_path);
    ASSERT_FALSE(server.address().empty());
    auto channel = grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials());
    auto ingest = v1::IngestService::NewStub(channel);
    const std::int64_t skeleton_id = RegisterSkeleton(*ingest);

    std::atomic<bool> server_gone{false};
    std::vector<std::thread> uploaders;
    for (int t = 0; t < kThreads; ++t) {
      uploaders.emplace_back([&, t] {
        auto stub = v1::IngestService::NewStub(channel);
        for (int n = 0; !server_gone && n < 200; ++n) {
          const std::string name = "crash-" + std::to_string(t) + "-" + std::to_string(n);
          ++attempted;
          v1::UploadClipResponse response;
          const grpc::Status status =
              UploadClip(*stub, ClipMetadataFor(name, skeleton_id, "run"), amc, &response, 8192);
          if (!status.ok()) return;  // the server is gone
          {
            std::lock_guard<std::mutex> lock(mutex);
            acknowledged.push_back({response.clip_id(), name, response.frame_count()});
          }
          acknowledgement.notify_one();
        }
      });
    }
    // Kill while uploads are in flight: as soon as enough have been acknowledged. (The server
    // logs a line per call; a few dozen fit in its stderr pipe, which nothing drains meanwhile.)
    {
      std::unique_lock<std::mutex> lock(mutex);
      acknowledgement.wait_for(lock, std::chrono::seconds(120),
                               [&] { return acknowledged.size() >= kAcknowledgedBeforeKill; });
    }
    server.Signal(SIGKILL);
    EXPECT_EQ(server.WaitForExit(std::chrono::seconds(10)), 128 + SIGKILL);
    server_gone = true;
    for (std::thread& uploader : uploaders) uploader.join();
  }
  ASSERT_GE(acknowledged.size(), static_cast<std::size_t>(kAcknowledgedBeforeKill));

  {
    ServerProcess server(db_path);
    ASSERT_FALSE(server.address().empty());
    auto channel = grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials());
    auto ingest = v1::IngestService::NewStub(channel);
    // Every acknowledged upload is there, whole.
    for (const Acknowledged& clip : acknowledged) {
      grpc::ClientContext context;
      v1::GetClipRequest request;
      request.set_clip_id(clip.id);
      v1::GetClipResponse response;
      const grpc::Status status = ingest->GetClip(&context, request, &response);
      ASSERT_TRUE(status.ok()) << clip.name << ": " << status.error_message();
      EXPECT_EQ(clip.frames, kFrames);
      EXPECT_EQ(response.clip().name(), clip.name);
      EXPECT_EQ(response.clip().frame_count(), kFrames);
      EXPECT_EQ(response.clip().window_count(), WindowsInRuns(response));
      EXPECT_FALSE(response.symbols().empty()) << clip.name;
    }
    // Everything stored is whole: acknowledged or not, each clip has all its frames, and no
    // clip appears that was never attempted.
    const std::vector<v1::ClipSummary> stored = ListAll(*ingest);
    EXPECT_GE(stored.size(), acknowledged.size());
    EXPECT_LE(stored.size(), static_cast<std::size_t>(attempted.load()));
    std::set<std::int64_t> acknowledged_ids;
    for (const Acknowledged& clip : acknowledged) acknowledged_ids.insert(clip.id);
    for (const v1::ClipSummary& clip : stored) {
      EXPECT_EQ(clip.frame_count(), kFrames) << clip.name();
      EXPECT_EQ(clip.name().rfind("crash-", 0), 0u) << clip.name();
    }
    for (const std::int64_t id : acknowledged_ids) {
      bool listed = false;
      for (const v1::ClipSummary& clip : stored) listed = listed || clip.clip_id() == id;
      EXPECT_TRUE(listed) << "acknowledged clip " << id << " is not listed";
    }
    server.Signal(SIGTERM);
    EXPECT_EQ(server.WaitForExit(std::chrono::seconds(30)), 0) << server.log();
  }

  auto store = storage::MotionStore::Open(db_path);
  ASSERT_TRUE(store.ok()) << store.status();
  EXPECT_TRUE((*store)->CheckIntegrity().ok());
}

// Starts an upload, sends its metadata and half its AMC, then leaves it open.
struct HalfUpload {
  HalfUpload(v1::IngestService::Stub& ingest, const v1::ClipMetadata& metadata,
             const std::string& amc) {
    writer = ingest.UploadClip(&context, &response);
    v1::UploadClipRequest request;
    *request.mutable_metadata() = metadata;
    EXPECT_TRUE(writer->Write(request));
    request.set_amc_chunk(amc.substr(0, amc.size() / 2));
    EXPECT_TRUE(writer->Write(request));
  }
  grpc::ClientContext context;
  v1::UploadClipResponse response;
  std::unique_ptr<grpc::ClientWriter<v1::UploadClipRequest>> writer;
};

TEST(FaultTest, StalledAndDisconnectedUploadsLeaveNothingAndBlockNobody) {
  TempDir dir;
  const LogCapture log(spdlog::level::debug);  // says when a clip stream is admitted
  TestServer server(TestServerOptions((dir.path() / "motionq.db").string()));
  const std::int64_t skeleton_id = RegisterSkeleton(server.ingest());
  const std::string amc = ReadTestData("141_01.amc");

  // A client that stalls with its upload half sent...
  auto stalled = std::make_unique<HalfUpload>(server.ingest(),
                                              ClipMetadataFor("stalled", skeleton_id, "run"), amc);
  // ...and one whose connection goes away mid-upload (its own channel, dropped).
  {
    auto channel =
        grpc::CreateChannel(server.server().address(), grpc::InsecureChannelCredentials());
    auto ingest = v1::IngestService::NewStub(channel);
    HalfUpload dropped(*ingest, ClipMetadataFor("dropped", skeleton_id, "run"), amc);
    dropped.context.TryCancel();
  }

  // Others are served meanwhile, promptly.
  const auto start = Clock::now();
  v1::UploadClipResponse uploaded;
  grpc::Status status =
      UploadClip(server.ingest(), ClipMetadataFor("other", skeleton_id, "run"), amc, &uploaded);
  ASSERT_TRUE(status.ok()) << status.error_message();
  grpc::ClientContext search_context;
  search_context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  v1::SearchByIdRequest search;
  search.set_clip_id(uploaded.clip_id());
  search.mutable_options()->set_include_self(true);
  v1::SearchResponse hits;
  status = server.query().SearchById(&search_context, search, &hits);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(10));
  EXPECT_EQ(server.ClipCount(), 1u);

  // The stalled client gives up: nothing of it is stored.
  stalled->context.TryCancel();
  EXPECT_EQ(stalled->writer->Finish().error_code(), grpc::StatusCode::CANCELLED);
  stalled.reset();

  // A client whose deadline passes while it stalls: DEADLINE_EXCEEDED, nothing stored.
  {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(500));
    v1::UploadClipResponse response;
    auto writer = server.ingest().UploadClip(&context, &response);
    v1::UploadClipRequest request;
    *request.mutable_metadata() = ClipMetadataFor("late", skeleton_id, "run");
    writer->Write(request);
    request.set_amc_chunk(amc.substr(0, amc.size() / 2));
    writer->Write(request);
    // Never half-closed: the call can only end by its deadline.
    EXPECT_EQ(writer->Finish().error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  }

  // Every upload the server admitted has ended (its handler logs one line when it returns), so
  // none can store anything after the listing below.
  const int admitted = log.Count("clip stream admitted");
  EXPECT_TRUE(log.WaitFor("IngestService/UploadClip code=", admitted, std::chrono::seconds(30)))
      << log.Text();
  const std::vector<v1::ClipSummary> stored = ListAll(server.ingest());
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0].name(), "other");
  EXPECT_EQ(server.ClipCount(), 1u);
}

}  // namespace
}  // namespace motionq::server::testing
