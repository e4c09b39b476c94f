#include "tests/server/server_test_util.h"

#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <gtest/gtest.h>
#include <openssl/sha.h>
#include <unistd.h>

#include "server/server_config.h"

namespace motionq::server::testing {

ServerOptions TestServerOptions(const std::string& db_path) {
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.engine.db_path = db_path;
  options.engine.default_codebook_path = DefaultCodebookPath();
  return options;
}

TestServer::TestServer(ServerOptions options) : options_(std::move(options)) { Start(); }

TestServer::~TestServer() { Stop(); }

void TestServer::Start() {
  auto server = MotionqServer::Start(options_);
  ASSERT_TRUE(server.ok()) << server.status();
  server_ = *std::move(server);
  channel_ = grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials());
  ingest_ = v1::IngestService::NewStub(channel_);
  query_ = v1::QueryService::NewStub(channel_);
  admin_ = v1::AdminService::NewStub(channel_);
}

void TestServer::Stop() {
  ingest_.reset();
  query_.reset();
  admin_.reset();
  channel_.reset();
  if (server_) {
    server_->Shutdown(std::chrono::seconds(5));
    server_->Wait();
    server_.reset();
  }
}

std::uint64_t TestServer::ClipCount() {
  grpc::ClientContext context;
  v1::GetStatsResponse stats;
  const grpc::Status status = admin().GetStats(&context, v1::GetStatsRequest(), &stats);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return stats.clip_count();
}

namespace {

template <typename Request, typename Response, typename Metadata, typename Stub, typename Method>
grpc::Status StreamClip(Stub& stub, Method method, const Metadata& metadata, std::string_view amc,
                        Response* response, std::size_t chunk_bytes) {
  grpc::ClientContext context;
  auto writer = (stub.*method)(&context, response);
  Request request;
  *request.mutable_metadata() = metadata;
  bool open = writer->Write(request);
  for (std::size_t at = 0; open && at < amc.size(); at += chunk_bytes) {
    request.set_amc_chunk(std::string(amc.substr(at, chunk_bytes)));
    open = writer->Write(request);
  }
  writer->WritesDone();
  return writer->Finish();
}

}  // namespace

grpc::Status UploadClip(v1::IngestService::Stub& stub, const v1::ClipMetadata& metadata,
                        std::string_view amc, v1::UploadClipResponse* response,
                        std::size_t chunk_bytes) {
  return StreamClip<v1::UploadClipRequest>(stub, &v1::IngestService::Stub::UploadClip, metadata,
                                           amc, response, chunk_bytes);
}

grpc::Status SearchByExample(v1::QueryService::Stub& stub, const v1::ExampleMetadata& metadata,
                             std::string_view amc, v1::SearchResponse* response,
                             std::size_t chunk_bytes) {
  return StreamClip<v1::SearchByExampleRequest>(stub, &v1::QueryService::Stub::SearchByExample,
                                                metadata, amc, response, chunk_bytes);
}

grpc::Status FindSegmentsByExample(v1::QueryService::Stub& stub,
                                   const v1::SegmentExampleMetadata& metadata, std::string_view amc,
                                   v1::FindSegmentsResponse* response, std::size_t chunk_bytes) {
  return StreamClip<v1::FindSegmentsByExampleRequest>(
      stub, &v1::QueryService::Stub::FindSegmentsByExample, metadata, amc, response, chunk_bytes);
}

grpc::Status ExportClip(v1::IngestService::Stub& stub, const v1::ExportClipRequest& request,
                        v1::ExportedClip* header, std::string* bytes, int* chunks) {
  grpc::ClientContext context;
  auto reader = stub.ExportClip(&context, request);
  v1::ExportClipResponse message;
  int count = 0;
  bool first = true;
  while (reader->Read(&message)) {
    if (first) {
      EXPECT_EQ(message.payload_case(), v1::ExportClipResponse::kHeader);
      *header = message.header();
      first = false;
      continue;
    }
    EXPECT_EQ(message.payload_case(), v1::ExportClipResponse::kChunk);
    bytes->append(message.chunk());
    ++count;
  }
  if (chunks != nullptr) *chunks = count;
  return reader->Finish();
}

grpc::Status Backup(v1::AdminService::Stub& stub, v1::BackupHeader* header, std::string* bytes,
                    v1::BackupTrailer* trailer) {
  grpc::ClientContext context;
  auto reader = stub.Backup(&context, v1::BackupRequest());
  v1::BackupResponse message;
  while (reader->Read(&message)) {
    switch (message.payload_case()) {
      case v1::BackupResponse::kHeader:
        EXPECT_TRUE(bytes->empty()) << "header after chunks";
        *header = message.header();
        break;
      case v1::BackupResponse::kChunk:
        bytes->append(message.chunk());
        break;
      case v1::BackupResponse::kTrailer:
        *trailer = message.trailer();
        break;
      default:
        ADD_FAILURE() << "empty backup message";
    }
  }
  return reader->Finish();
}

std::string Sha256Hex(std::string_view bytes) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), digest);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned char byte : digest) {
    hex.push_back(kHex[byte >> 4]);
    hex.push_back(kHex[byte & 0xf]);
  }
  return hex;
}

v1::ClipMetadata ClipMetadataFor(const std::string& name, std::int64_t skeleton_id,
                                 const std::string& label) {
  v1::ClipMetadata metadata;
  metadata.set_name(name);
  metadata.set_skeleton_id(skeleton_id);
  metadata.set_label(label);
  metadata.set_fps(120);
  return metadata;
}

}  // namespace motionq::server::testing
