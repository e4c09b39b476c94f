// Helpers for the server tests: a real MotionqServer on a loopback port chosen by the OS, over a
// real database file in a fresh temporary folder, plus clients for its services.
#ifndef MOTIONQ_TESTS_SERVER_SERVER_TEST_UTIL_H_
#define MOTIONQ_TESTS_SERVER_SERVER_TEST_UTIL_H_

#include <grpcpp/channel.h>

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "motionq/v1/admin.grpc.pb.h"
#include "motionq/v1/ingest.grpc.pb.h"
#include "motionq/v1/query.grpc.pb.h"
#include "server/server.h"
#include "tests/testing/files.h"
#include "tests/testing/log_capture.h"
#include "tests/testing/server_process.h"
#include "tests/testing/temp_dir.h"

namespace motionq::server::testing {

struct SampleClip {
  const char* amc;
  const char* asf;
  const char* label;
};

// The clips of tests/data with their skeletons and categories: LF and CRLF files over four
// skeletons (141 has no ASF of its own; CMU skeletons share one layout, tests/data/README.md).
inline constexpr SampleClip kSampleClips[] = {
    {"07_01.amc", "07.asf", "walk"}, {"07_02.amc", "07.asf", "walk"},
    {"09_01.amc", "09.asf", "run"},  {"16_35.amc", "16.asf", "run"},
    {"141_01.amc", "07.asf", "run"}, {"131_07.amc", "131.asf", "jump"},
};

using ::motionq::testing::LogCapture;
using ::motionq::testing::ReadFileOrFail;
using ::motionq::testing::ReadTestData;
using ::motionq::testing::ServerProcess;
using ::motionq::testing::TempDir;

// Options for a server on 127.0.0.1:0 over `db_path` with the shipped default codebook.
ServerOptions TestServerOptions(const std::string& db_path);

// A started server and a channel to it. Stop() shuts it down (closing the database); Start()
// brings up a new server over the same options.
class TestServer {
 public:
  explicit TestServer(ServerOptions options);
  ~TestServer();

  void Start();
  void Stop();

  MotionqServer& server() { return *server_; }
  std::shared_ptr<grpc::Channel> channel() const { return channel_; }
  v1::IngestService::Stub& ingest() { return *ingest_; }
  v1::QueryService::Stub& query() { return *query_; }
  v1::AdminService::Stub& admin() { return *admin_; }

  // Clip count as GetStats reports it (fails the test on error).
  std::uint64_t ClipCount();

 private:
  ServerOptions options_;
  std::unique_ptr<MotionqServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::IngestService::Stub> ingest_;
  std::unique_ptr<v1::QueryService::Stub> query_;
  std::unique_ptr<v1::AdminService::Stub> admin_;
};

// Streams `metadata` then `amc` in chunks of `chunk_bytes`.
grpc::Status UploadClip(v1::IngestService::Stub& stub, const v1::ClipMetadata& metadata,
                        std::string_view amc, v1::UploadClipResponse* response,
                        std::size_t chunk_bytes = 16 * 1024);
grpc::Status SearchByExample(v1::QueryService::Stub& stub, const v1::ExampleMetadata& metadata,
                             std::string_view amc, v1::SearchResponse* response,
                             std::size_t chunk_bytes = 16 * 1024);

grpc::Status FindSegmentsByExample(v1::QueryService::Stub& stub,
                                   const v1::SegmentExampleMetadata& metadata, std::string_view amc,
                                   v1::FindSegmentsResponse* response,
                                   std::size_t chunk_bytes = 16 * 1024);

// Reads a whole ExportClip stream: its header, the bytes of its chunks and their count.
grpc::Status ExportClip(v1::IngestService::Stub& stub, const v1::ExportClipRequest& request,
                        v1::ExportedClip* header, std::string* bytes, int* chunks = nullptr);
// Reads a whole Backup stream.
grpc::Status Backup(v1::AdminService::Stub& stub, v1::BackupHeader* header, std::string* bytes,
                    v1::BackupTrailer* trailer);

// Lowercase hex SHA-256.
std::string Sha256Hex(std::string_view bytes);

// Metadata naming a stored skeleton.
v1::ClipMetadata ClipMetadataFor(const std::string& name, std::int64_t skeleton_id,
                                 const std::string& label);

}  // namespace motionq::server::testing

#endif  // MOTIONQ_TESTS_SERVER_SERVER_TEST_UTIL_H_
