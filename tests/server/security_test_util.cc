#include "tests/server/security_test_util.h"

#include <grpcpp/client_context.h>
#include <grpcpp/completion_queue.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/support/byte_buffer.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "server/server_config.h"

namespace motionq::server::testing {
namespace {

grpc::ByteBuffer ToBuffer(const std::string& bytes) {
  grpc::Slice slice(bytes);
  return grpc::ByteBuffer(&slice, 1);
}

std::string ToString(const grpc::ByteBuffer& buffer) {
  std::vector<grpc::Slice> slices;
  if (!buffer.Dump(&slices).ok()) return "";
  std::string bytes;
  for (const grpc::Slice& slice : slices) {
    bytes.append(reinterpret_cast<const char*>(slice.begin()), slice.size());
  }
  return bytes;
}

}  // namespace

void MakeTestCerts(const std::filesystem::path& dir) {
  const std::string command = std::string("bash ") + MOTIONQ_SOURCE_DIR +
                              "/scripts/make-test-certs.sh '" + dir.string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
}

SecuredServer::SecuredServer(const std::string& db_path, const SecurityOptions& security) {
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.engine.db_path = db_path;
  options.engine.default_codebook_path = DefaultCodebookPath();
  options.security = security;
  auto server = MotionqServer::Start(options);
  EXPECT_TRUE(server.ok()) << server.status();
  if (server.ok()) server_ = *std::move(server);
}

SecuredServer::~SecuredServer() = default;

grpc::Status RawCall(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                     const std::string& request, const std::string& token, std::string* response) {
  grpc::GenericStub stub(channel);
  grpc::CompletionQueue queue;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  if (!token.empty()) context.AddMetadata("authorization", "Bearer " + token);
  // One operation at a time on the generic (bidirectional) call: start, send the request and
  // half-close, read every response until the stream ends, then the status.
  const auto await = [&queue]() {
    void* tag = nullptr;
    bool ok = false;
    EXPECT_TRUE(queue.Next(&tag, &ok));
    return ok;
  };
  std::unique_ptr<grpc::GenericClientAsyncReaderWriter> call =
      stub.PrepareCall(&context, method, &queue);
  call->StartCall(nullptr);
  if (await()) {
    call->WriteLast(ToBuffer(request), grpc::WriteOptions(), nullptr);
    await();
    bool first = true;
    grpc::ByteBuffer reply;
    for (call->Read(&reply, nullptr); await(); call->Read(&reply, nullptr)) {
      if (first && response != nullptr) *response = ToString(reply);
      first = false;
    }
  }
  grpc::Status status;
  call->Finish(&status, nullptr);
  await();
  if (response != nullptr && !status.ok()) response->clear();
  return status;
}

grpc::Status HealthCheck(const std::shared_ptr<grpc::Channel>& channel, bool* serving) {
  std::string response;
  const grpc::Status status = RawCall(channel, "/grpc.health.v1.Health/Check", "", "", &response);
  // HealthCheckResponse { ServingStatus status = 1; }: SERVING is 1, encoded 08 01.
  *serving = status.ok() && response == std::string("\x08\x01", 2);
  return status;
}

}  // namespace motionq::server::testing
