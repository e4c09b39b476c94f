// End-to-end tests of motionq-server's services: a real server on a loopback port, a real
// SQLite file, real CMU clips from tests/data.
#include <grpcpp/client_context.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "tests/server/server_test_util.h"

namespace motionq::server::testing {
namespace {

class ServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { spdlog::set_level(spdlog::level::warn); }

  ServerTest() : server_(TestServerOptions((dir_.path() / "motionq.db").string())) {}

  std::int64_t RegisterSkeleton(const std::string& asf) {
    if (auto it = skeleton_ids_.find(asf); it != skeleton_ids_.end()) return it->second;
    grpc::ClientContext context;
    v1::RegisterSkeletonRequest request;
    request.set_asf_text(ReadTestData(asf));
    v1::RegisterSkeletonResponse response;
    const grpc::Status status = server_.ingest().RegisterSkeleton(&context, request, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    EXPECT_EQ(response.channel_count(), 62u);
    skeleton_ids_[asf] = response.skeleton_id();
    return response.skeleton_id();
  }

  // Uploads every sample clip; returns clip ids by file name.
  std::map<std::string, std::int64_t> UploadSamples() {
    std::map<std::string, std::int64_t> ids;
    for (const SampleClip& sample : kSampleClips) {
      v1::UploadClipResponse response;
      const grpc::Status status = UploadClip(
          server_.ingest(), ClipMetadataFor(sample.amc, RegisterSkeleton(sample.asf), sample.label),
          ReadTestData(sample.amc), &response);
      EXPECT_TRUE(status.ok()) << sample.amc << ": " << status.error_message();
      ids[sample.amc] = response.clip_id();
    }
    return ids;
  }

  v1::SearchResponse SearchById(std::int64_t clip_id, int top_k = 5,
                                v1::Rerank rerank = v1::RERANK_UNSPECIFIED) {
    grpc::ClientContext context;
    v1::SearchByIdRequest request;
    request.set_clip_id(clip_id);
    request.mutable_options()->set_top_k(top_k);
    request.mutable_options()->set_rerank(rerank);
    v1::SearchResponse response;
    const grpc::Status status = server_.query().SearchById(&context, request, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return response;
  }

  // Uploads `amc` under 07.asf and expects INVALID_ARGUMENT whose message contains `expected`.
  void ExpectRejectedClip(const std::string& amc, const std::string& expected) {
    const std::uint64_t before = server_.ClipCount();
    v1::UploadClipResponse response;
    const grpc::Status status =
        UploadClip(server_.ingest(), ClipMetadataFor("bad.amc", RegisterSkeleton("07.asf"), "walk"),
                   amc, &response, /*chunk_bytes=*/4096);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_NE(status.error_message().find(expected), std::string::npos)
        << "message: " << status.error_message();
    EXPECT_EQ(server_.ClipCount(), before);
  }

  TempDir dir_;
  TestServer server_;
  std::map<std::string, std::int64_t> skeleton_ids_;
};

TEST_F(ServerTest, UploadReturnsQuantizationUnderTheDefaultCodebook) {
  v1::UploadClipResponse response;
  const std::string amc = ReadTestData("07_01.amc");
  ASSERT_TRUE(UploadClip(server_.ingest(),
                         ClipMetadataFor("07_01.amc", RegisterSkeleton("07.asf"), "walk"), amc,
                         &response)
                  .ok());
  EXPECT_TRUE(response.created());
  EXPECT_EQ(response.frame_count(), 316u);
  EXPECT_EQ(response.codebook_version(), 1);
  ASSERT_EQ(response.histogram().bins_size(), 8);
  double sum = 0;
  for (double bin : response.histogram().bins()) sum += bin;
  EXPECT_NEAR(sum, 1.0, 1e-9);
  std::uint32_t windows = 0;
  for (const v1::SymbolRun& run : response.symbols()) {
    EXPECT_GT(run.length(), 0u);
    windows += run.length();
  }
  EXPECT_GT(windows, 0u);

  // The same bytes under the same skeleton and name are the same clip.
  v1::UploadClipResponse again;
  ASSERT_TRUE(UploadClip(server_.ingest(),
                         ClipMetadataFor("07_01.amc", RegisterSkeleton("07.asf"), "walk"), amc,
                         &again, /*chunk_bytes=*/777)
                  .ok());
  EXPECT_FALSE(again.created());
  EXPECT_EQ(again.clip_id(), response.clip_id());
  EXPECT_EQ(server_.ClipCount(), 1u);

  grpc::ClientContext context;
  v1::GetClipRequest get;
  get.set_clip_id(response.clip_id());
  v1::GetClipResponse clip;
  ASSERT_TRUE(server_.ingest().GetClip(&context, get, &clip).ok());
  EXPECT_EQ(clip.clip().name(), "07_01.amc");
  EXPECT_EQ(clip.clip().label(), "walk");
  EXPECT_EQ(clip.clip().frame_count(), 316u);
  EXPECT_EQ(clip.clip().window_count(), windows);
  EXPECT_EQ(clip.symbols_size(), response.symbols_size());
}

TEST_F(ServerTest, UploadWithInlineSkeletonRegistersIt) {
  v1::ClipMetadata metadata;
  metadata.set_name("09_01.amc");
  metadata.set_asf_text(ReadTestData("09.asf"));
  v1::UploadClipResponse response;
  ASSERT_TRUE(UploadClip(server_.ingest(), metadata, ReadTestData("09_01.amc"), &response).ok());
  EXPECT_GT(response.skeleton_id(), 0);
  EXPECT_EQ(RegisterSkeleton("09.asf"), response.skeleton_id());
}

TEST_F(ServerTest, SearchByExampleFindsTheStoredClipFirstAtDistanceZero) {
  const auto ids = UploadSamples();
  for (const char* name : {"07_01.amc", "09_01.amc", "131_07.amc"}) {
    v1::ExampleMetadata metadata;
    metadata.set_asf_text(ReadTestData(name == std::string("131_07.amc") ? "131.asf"
                                       : name[1] == '7'                  ? "07.asf"
                                                                         : "09.asf"));
    metadata.set_fps(120);
    metadata.mutable_options()->set_top_k(3);
    v1::SearchResponse response;
    const grpc::Status status =
        SearchByExample(server_.query(), metadata, ReadTestData(name), &response, 5000);
    ASSERT_TRUE(status.ok()) << status.error_message();
    ASSERT_GE(response.hits_size(), 1);
    EXPECT_EQ(response.hits(0).clip_id(), ids.at(name)) << name;
    EXPECT_EQ(response.hits(0).distance(), 0.0) << name;
    EXPECT_EQ(response.hits(0).histogram_distance(), 0.0) << name;
    EXPECT_EQ(response.metric(), v1::METRIC_CHI_SQUARE);
    EXPECT_EQ(response.rerank(), v1::RERANK_DTW_FEATURES);
    EXPECT_GT(response.query_symbols_size(), 0);
  }
  EXPECT_EQ(server_.ClipCount(), std::size(kSampleClips));  // searching stored nothing
}

TEST_F(ServerTest, SearchByExampleReturnsTheExamplesPosesWhenAsked) {
  UploadSamples();
  v1::ExampleMetadata metadata;
  metadata.set_asf_text(ReadTestData("07.asf"));
  metadata.set_query_poses(3);
  v1::SearchResponse response;
  grpc::Status status =
      SearchByExample(server_.query(), metadata, ReadTestData("07_01.amc"), &response, 5000);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(response.query_poses().poses_size(), 3);
  EXPECT_EQ(response.query_poses().poses(2).frame(), 315u);
  EXPECT_EQ(response.query_poses().poses(0).positions_size(),
            3 * response.query_poses().joints_size());

  // Without asking, none; more than 64 is refused before the search.
  metadata.set_query_poses(0);
  ASSERT_TRUE(
      SearchByExample(server_.query(), metadata, ReadTestData("07_01.amc"), &response, 5000).ok());
  EXPECT_EQ(response.query_poses().poses_size(), 0);
  metadata.set_query_poses(65);
  status = SearchByExample(server_.query(), metadata, ReadTestData("07_01.amc"), &response, 5000);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("query_poses must be 0..64"), std::string::npos)
      << status.error_message();
}

TEST_F(ServerTest, SearchByIdReturnsAClipOfTheSameCategoryFirst) {
  const auto ids = UploadSamples();
  for (const char* name : {"07_01.amc", "09_01.amc"}) {
    const v1::SearchResponse response = SearchById(ids.at(name));
    ASSERT_GE(response.hits_size(), 1);
    const std::string expected = name[1] == '7' ? "walk" : "run";
    EXPECT_EQ(response.hits(0).label(), expected) << name << " matched " << response.hits(0).name();
    for (const v1::SearchHit& hit : response.hits()) {
      EXPECT_NE(hit.clip_id(), ids.at(name)) << "the query itself is excluded by default";
      EXPECT_EQ(hit.histogram().bins_size(), 8);
    }
    for (int i = 1; i < response.hits_size(); ++i) {
      EXPECT_LE(response.hits(i - 1).distance(), response.hits(i).distance());
    }
  }
}

// Under the default codebook, walks and runs share one histogram (every window "AL"), which
// is why DTW over the features is the default. The other modes still answer consistently.
TEST_F(ServerTest, HistogramOnlyAndSymbolDtwModes) {
  const auto ids = UploadSamples();
  const v1::SearchResponse histogram = SearchById(ids.at("09_01.amc"), 10, v1::RERANK_NONE);
  EXPECT_EQ(histogram.rerank(), v1::RERANK_NONE);
  ASSERT_EQ(histogram.hits_size(), static_cast<int>(std::size(kSampleClips)) - 1);
  for (int i = 0; i < histogram.hits_size(); ++i) {
    EXPECT_EQ(histogram.hits(i).distance(), histogram.hits(i).histogram_distance());
    if (i > 0) {
      const auto& previous = histogram.hits(i - 1);
      const auto& hit = histogram.hits(i);
      EXPECT_TRUE(previous.distance() < hit.distance() ||
                  (previous.distance() == hit.distance() && previous.clip_id() < hit.clip_id()));
    }
  }
  const v1::SearchResponse symbols = SearchById(ids.at("09_01.amc"), 3, v1::RERANK_DTW_SYMBOLS);
  EXPECT_EQ(symbols.rerank(), v1::RERANK_DTW_SYMBOLS);
  EXPECT_EQ(symbols.hits_size(), 3);
  const v1::SearchResponse features = SearchById(ids.at("09_01.amc"), 3);
  EXPECT_EQ(features.rerank(), v1::RERANK_DTW_FEATURES);
}

TEST_F(ServerTest, SearchFiltersAndIncludeSelf) {
  const auto ids = UploadSamples();
  grpc::ClientContext context;
  v1::SearchByIdRequest request;
  request.set_clip_id(ids.at("09_01.amc"));
  request.mutable_options()->set_top_k(10);
  request.mutable_options()->set_include_self(true);
  request.mutable_options()->mutable_filter()->set_label("run");
  v1::SearchResponse response;
  ASSERT_TRUE(server_.query().SearchById(&context, request, &response).ok());
  ASSERT_EQ(response.hits_size(), 3);  // the three runs, the query itself first
  EXPECT_EQ(response.hits(0).clip_id(), ids.at("09_01.amc"));
  EXPECT_EQ(response.hits(0).distance(), 0.0);
  for (const v1::SearchHit& hit : response.hits()) EXPECT_EQ(hit.label(), "run");
}

// More hits than fit in the first block of SearchById's per-call arena: the response grows
// past it and arrives whole.
TEST_F(ServerTest, LargeSearchResponsesArriveWhole) {
  const std::string amc = ReadTestData("09_01.amc");
  const std::int64_t skeleton = RegisterSkeleton("09.asf");
  constexpr int kCopies = 60;
  std::vector<std::int64_t> ids;
  for (int i = 0; i < kCopies; ++i) {
    v1::UploadClipResponse response;
    const grpc::Status status =
        UploadClip(server_.ingest(), ClipMetadataFor("run_" + std::to_string(i), skeleton, "run"),
                   amc, &response);
    ASSERT_TRUE(status.ok()) << status.error_message();
    ids.push_back(response.clip_id());
  }
  for (v1::Rerank rerank : {v1::RERANK_NONE, v1::RERANK_UNSPECIFIED}) {
    const v1::SearchResponse response = SearchById(ids[0], 100, rerank);
    ASSERT_EQ(response.hits_size(), kCopies - 1);
    for (int i = 0; i < response.hits_size(); ++i) {
      const v1::SearchHit& hit = response.hits(i);
      EXPECT_EQ(hit.clip_id(), ids[i + 1]) << "equal distances come by increasing id";
      EXPECT_EQ(hit.name(), "run_" + std::to_string(i + 1));
      EXPECT_EQ(hit.distance(), 0.0);  // the same motion under another name
      EXPECT_EQ(hit.histogram().bins_size(), 8);
    }
  }
}

TEST_F(ServerTest, ListGetAndDelete) {
  const auto ids = UploadSamples();
  std::vector<std::int64_t> listed;
  std::string token;
  do {
    grpc::ClientContext context;
    v1::ListClipsRequest request;
    request.set_page_size(4);
    request.set_page_token(token);
    v1::ListClipsResponse response;
    ASSERT_TRUE(server_.ingest().ListClips(&context, request, &response).ok());
    for (const v1::ClipSummary& clip : response.clips()) listed.push_back(clip.clip_id());
    token = response.next_page_token();
  } while (!token.empty());
  EXPECT_EQ(listed.size(), std::size(kSampleClips));
  EXPECT_TRUE(std::is_sorted(listed.begin(), listed.end()));

  {
    grpc::ClientContext context;
    v1::ListClipsRequest request;
    request.mutable_filter()->set_label("walk");
    v1::ListClipsResponse response;
    ASSERT_TRUE(server_.ingest().ListClips(&context, request, &response).ok());
    EXPECT_EQ(response.clips_size(), 2);
  }

  const std::int64_t victim = ids.at("07_02.amc");
  {
    grpc::ClientContext context;
    v1::DeleteClipRequest request;
    request.set_clip_id(victim);
    v1::DeleteClipResponse response;
    ASSERT_TRUE(server_.ingest().DeleteClip(&context, request, &response).ok());
  }
  EXPECT_EQ(server_.ClipCount(), std::size(kSampleClips) - 1);
  const v1::SearchResponse remaining = SearchById(ids.at("07_01.amc"), 10);
  for (const v1::SearchHit& hit : remaining.hits()) {
    EXPECT_NE(hit.clip_id(), victim);
  }
  grpc::ClientContext get_context;
  v1::GetClipRequest get;
  get.set_clip_id(victim);
  v1::GetClipResponse clip;
  EXPECT_EQ(server_.ingest().GetClip(&get_context, get, &clip).error_code(),
            grpc::StatusCode::NOT_FOUND);
  grpc::ClientContext delete_context;
  v1::DeleteClipRequest again;
  again.set_clip_id(victim);
  v1::DeleteClipResponse ignored;
  EXPECT_EQ(server_.ingest().DeleteClip(&delete_context, again, &ignored).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST_F(ServerTest, BadClipsAreRejectedWithTheReadersMessageAndNothingIsStored) {
  UploadSamples();
  const std::string good = ReadTestData("07_01.amc");

  // Truncated in the middle of the last frame's segment lines.
  const std::size_t cut = good.rfind("lfoot");
  ExpectRejectedClip(good.substr(0, cut), "bad.amc:");

  std::string nan = good;
  nan.replace(nan.find("root ") + 5, 1, "nan ");
  ExpectRejectedClip(nan, "bad.amc:");

  // One value too many on a segment line.
  std::string extra = good;
  const std::size_t thorax = extra.find("\nthorax ");
  extra.insert(extra.find('\n', thorax + 1), " 1.5");
  ExpectRejectedClip(extra, "expected 3 values for segment 'thorax', got 4");

  std::string garbage(3000, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<char>((i * 131) % 256);
  ExpectRejectedClip(garbage, "bad.amc:1: binary data");

  ExpectRejectedClip("", "");

  // The server keeps serving, and the good clips are untouched.
  EXPECT_EQ(server_.ClipCount(), std::size(kSampleClips));
  EXPECT_GE(SearchById(1).hits_size(), 1);
}

TEST_F(ServerTest, BadSkeletonsAreRejected) {
  const std::string asf = ReadTestData("07.asf");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"not an asf file\n\x01\x02\x03", ""},
      {asf.substr(0, asf.find(":hierarchy")) + ":hierarchy\nbegin\nroot lhipjoint\n"
                                               "lhipjoint root\nend\n",
       ""},
      {std::string(asf).replace(asf.find("dof rx ry rz"), 12, "dof rx ry qq"),
       "skeleton:31: expected a dof"},
  };
  for (const auto& [text, expected] : bad) {
    grpc::ClientContext context;
    v1::RegisterSkeletonRequest request;
    request.set_asf_text(text);
    v1::RegisterSkeletonResponse response;
    const grpc::Status status = server_.ingest().RegisterSkeleton(&context, request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_NE(status.error_message().find(expected), std::string::npos) << status.error_message();
  }
  // Inline in an upload: also INVALID_ARGUMENT, nothing stored.
  v1::ClipMetadata metadata;
  metadata.set_name("07_01.amc");
  metadata.set_asf_text(bad[0].first);
  v1::UploadClipResponse response;
  EXPECT_EQ(
      UploadClip(server_.ingest(), metadata, ReadTestData("07_01.amc"), &response).error_code(),
      grpc::StatusCode::INVALID_ARGUMENT);
  grpc::ClientContext context;
  v1::GetStatsResponse stats;
  ASSERT_TRUE(server_.admin().GetStats(&context, v1::GetStatsRequest(), &stats).ok());
  EXPECT_EQ(stats.clip_count(), 0u);
  EXPECT_EQ(stats.skeleton_count(), 0u);
}

TEST_F(ServerTest, RequestErrorsHaveTheirCodes) {
  const std::string amc = ReadTestData("07_01.amc");
  v1::UploadClipResponse response;
  // Unknown skeleton.
  EXPECT_EQ(
      UploadClip(server_.ingest(), ClipMetadataFor("x.amc", 999, ""), amc, &response).error_code(),
      grpc::StatusCode::FAILED_PRECONDITION);
  // No metadata first.
  {
    grpc::ClientContext context;
    auto writer = server_.ingest().UploadClip(&context, &response);
    v1::UploadClipRequest chunk;
    chunk.set_amc_chunk(amc.substr(0, 100));
    writer->Write(chunk);
    writer->WritesDone();
    EXPECT_EQ(writer->Finish().error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  }
  // Missing name.
  EXPECT_EQ(UploadClip(server_.ingest(), ClipMetadataFor("", RegisterSkeleton("07.asf"), ""), amc,
                       &response)
                .error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  // Unknown clip.
  grpc::ClientContext context;
  v1::SearchByIdRequest search;
  search.set_clip_id(12345);
  v1::SearchResponse found;
  EXPECT_EQ(server_.query().SearchById(&context, search, &found).error_code(),
            grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(server_.ClipCount(), 0u);
}

TEST(ServerLimitsTest, UploadsOverTheLimitAreResourceExhausted) {
  spdlog::set_level(spdlog::level::warn);
  TempDir dir;
  ServerOptions options = TestServerOptions((dir.path() / "motionq.db").string());
  options.engine.max_upload_bytes = 100000;
  TestServer server(options);
  v1::ClipMetadata metadata;
  metadata.set_name("07_01.amc");
  metadata.set_asf_text(ReadTestData("07.asf"));
  v1::UploadClipResponse response;
  const grpc::Status status =
      UploadClip(server.ingest(), metadata, ReadTestData("07_01.amc"), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << status.error_message();
  EXPECT_EQ(server.ClipCount(), 0u);
  // A clip under the limit still goes in.
  metadata.set_name("141_01.amc");
  EXPECT_TRUE(UploadClip(server.ingest(), metadata, ReadTestData("141_01.amc"), &response).ok());
}

TEST_F(ServerTest, DeadlineExpiringMidUploadStoresNothing) {
  const LogCapture log;  // the upload's handler logs one line when it returns
  const std::string amc = ReadTestData("07_01.amc");
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(300));
  v1::UploadClipResponse response;
  auto writer = server_.ingest().UploadClip(&context, &response);
  v1::UploadClipRequest request;
  *request.mutable_metadata() = ClipMetadataFor("07_01.amc", RegisterSkeleton("07.asf"), "walk");
  ASSERT_TRUE(writer->Write(request));
  request.set_amc_chunk(amc.substr(0, amc.size() / 2));
  ASSERT_TRUE(writer->Write(request));
  // The rest never comes: the call can only end by its deadline.
  EXPECT_EQ(writer->Finish().error_code(), grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_TRUE(log.WaitFor("IngestService/UploadClip code=", 1, std::chrono::seconds(30)))
      << log.Text();
  EXPECT_EQ(server_.ClipCount(), 0u);
}

TEST_F(ServerTest, RestartOnTheSameFileAnswersTheSame) {
  const auto ids = UploadSamples();
  const std::vector<std::int64_t> queries = {ids.at("07_01.amc"), ids.at("09_01.amc")};
  std::vector<v1::SearchResponse> before;
  for (std::int64_t id : queries) before.push_back(SearchById(id));
  server_.Stop();
  server_.Start();
  EXPECT_EQ(server_.ClipCount(), std::size(kSampleClips));
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const v1::SearchResponse after = SearchById(queries[q]);
    ASSERT_EQ(after.hits_size(), before[q].hits_size());
    for (int i = 0; i < after.hits_size(); ++i) {
      EXPECT_EQ(after.hits(i).clip_id(), before[q].hits(i).clip_id());
      EXPECT_EQ(after.hits(i).distance(), before[q].hits(i).distance());
    }
  }
}

TEST_F(ServerTest, TrainCodebookSwitchesEveryClipToTheNewVersion) {
  const auto ids = UploadSamples();
  grpc::ClientContext context;
  v1::TrainCodebookRequest request;
  request.set_seed(7);
  v1::TrainCodebookResponse trained;
  const grpc::Status status = server_.admin().TrainCodebook(&context, request, &trained);
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(trained.codebook_version(), 2);
  EXPECT_EQ(trained.training_clip_count(), std::size(kSampleClips));
  EXPECT_EQ(trained.requantized_clip_count(), std::size(kSampleClips));

  const v1::SearchResponse response = SearchById(ids.at("07_01.amc"), 10, v1::RERANK_NONE);
  EXPECT_EQ(response.codebook_version(), 2);
  EXPECT_EQ(response.hits_size(), static_cast<int>(std::size(kSampleClips)) - 1);
  grpc::ClientContext stats_context;
  v1::GetStatsResponse stats;
  ASSERT_TRUE(server_.admin().GetStats(&stats_context, v1::GetStatsRequest(), &stats).ok());
  EXPECT_EQ(stats.active_codebook_version(), 2);
  EXPECT_EQ(stats.codebook_count(), 2u);
  EXPECT_GT(stats.database_bytes(), 0u);
  EXPECT_EQ(stats.active_codebook().components_size(), 8);

  // DTW re-ranking reads features normalised under the new codebook: the same as a restarted
  // server, which normalises them afresh from the database, answers.
  const v1::SearchResponse reranked = SearchById(ids.at("07_01.amc"));
  server_.Stop();
  server_.Start();
  const v1::SearchResponse restarted = SearchById(ids.at("07_01.amc"));
  ASSERT_EQ(restarted.hits_size(), reranked.hits_size());
  for (int i = 0; i < reranked.hits_size(); ++i) {
    EXPECT_EQ(restarted.hits(i).clip_id(), reranked.hits(i).clip_id());
    EXPECT_EQ(restarted.hits(i).distance(), reranked.hits(i).distance());
  }

  // A filter that matches nothing cannot train.
  grpc::ClientContext empty_context;
  request.mutable_filter()->set_label("no such label");
  EXPECT_EQ(server_.admin().TrainCodebook(&empty_context, request, &trained).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
}

TEST_F(ServerTest, ConcurrentUploadsAndQueriesLoseNothing) {
  const auto ids = UploadSamples();
  const std::int64_t skeleton = RegisterSkeleton("07.asf");
  const std::string amc = ReadTestData("141_01.amc");
  constexpr int kThreads = 8;
  constexpr int kUploadsPerThread = 4;
  constexpr int kQueriesPerThread = 20;
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kQueriesPerThread; ++i) {
        if (i % (kQueriesPerThread / kUploadsPerThread) == 0) {
          // Distinct names make distinct clips out of the same bytes.
          v1::UploadClipResponse response;
          const auto metadata = ClipMetadataFor(
              "copy-" + std::to_string(t) + "-" + std::to_string(i) + ".amc", skeleton, "run");
          if (!UploadClip(server_.ingest(), metadata, amc, &response, 8192).ok() ||
              !response.created()) {
            ++failures;
          }
        }
        grpc::ClientContext context;
        v1::SearchByIdRequest request;
        request.set_clip_id(ids.at(i % 2 ? "07_01.amc" : "09_01.amc"));
        v1::SearchResponse response;
        if (!server_.query().SearchById(&context, request, &response).ok() ||
            response.hits_size() == 0) {
          ++failures;
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(server_.ClipCount(), std::size(kSampleClips) + kThreads * kUploadsPerThread);
  EXPECT_EQ(server_.server().engine().index().size(),
            std::size(kSampleClips) + kThreads * kUploadsPerThread);
}

}  // namespace
}  // namespace motionq::server::testing
