// Generic tools must work against the server: grpc.health.v1 reports SERVING and server
// reflection lists the motionq services. The calls are made with gRPC's generic stub and the
// messages encoded by hand on the wire (their schemas are tiny), because the Debian packages
// ship neither health.proto nor reflection.proto.
#include <google/protobuf/unknown_field_set.h>
#include <grpcpp/client_context.h>
#include <grpcpp/completion_queue.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/support/byte_buffer.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <set>
#include <string>

#include "tests/server/server_test_util.h"

namespace motionq::server::testing {
namespace {

std::string ToString(const grpc::ByteBuffer& buffer) {
  std::vector<grpc::Slice> slices;
  EXPECT_TRUE(buffer.Dump(&slices).ok());
  std::string bytes;
  for (const grpc::Slice& slice : slices) {
    bytes.append(reinterpret_cast<const char*>(slice.begin()), slice.size());
  }
  return bytes;
}

grpc::ByteBuffer ToBuffer(const std::string& bytes) {
  grpc::Slice slice(bytes);
  return grpc::ByteBuffer(&slice, 1);
}

// Waits for the completion queue to hand back `tag`.
bool Await(grpc::CompletionQueue& queue, void* tag) {
  void* got = nullptr;
  bool ok = false;
  EXPECT_TRUE(queue.Next(&got, &ok));
  EXPECT_EQ(got, tag);
  return ok;
}

// A length-delimited string field on the wire: tag, varint length (< 128 here), bytes.
std::string StringField(int number, const std::string& value) {
  std::string out;
  out += static_cast<char>((number << 3) | 2);
  out += static_cast<char>(value.size());
  return out + value;
}

// grpc.health.v1.Health/Check for `service`; returns HealthCheckResponse.status (1 = SERVING).
int HealthStatus(grpc::GenericStub& stub, const std::string& service) {
  grpc::CompletionQueue queue;
  grpc::ClientContext context;
  const std::string request = service.empty() ? "" : StringField(1, service);
  auto call =
      stub.PrepareUnaryCall(&context, "/grpc.health.v1.Health/Check", ToBuffer(request), &queue);
  call->StartCall();
  grpc::ByteBuffer response;
  grpc::Status status;
  call->Finish(&response, &status, &queue);
  Await(queue, &queue);
  EXPECT_TRUE(status.ok()) << status.error_message();
  google::protobuf::UnknownFieldSet fields;
  EXPECT_TRUE(fields.ParseFromString(ToString(response)));
  for (int i = 0; i < fields.field_count(); ++i) {
    if (fields.field(i).number() == 1) return static_cast<int>(fields.field(i).varint());
  }
  return 0;  // proto3 default: UNKNOWN
}

TEST(HealthReflectionTest, HealthIsServingAndReflectionListsTheServices) {
  spdlog::set_level(spdlog::level::warn);
  TempDir dir;
  TestServer server(TestServerOptions((dir.path() / "motionq.db").string()));
  grpc::GenericStub stub(server.channel());

  EXPECT_EQ(HealthStatus(stub, ""), 1);
  EXPECT_EQ(HealthStatus(stub, "motionq.v1.QueryService"), 1);

  // ServerReflectionInfo is a bidirectional stream: send list_services (field 7), read one
  // ServerReflectionResponse whose list_services_response (field 6) holds ServiceResponse
  // messages (field 1) with the name in field 1.
  grpc::CompletionQueue queue;
  grpc::ClientContext context;
  auto call = stub.PrepareCall(
      &context, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &queue);
  int tag = 0;
  call->StartCall(&tag);
  ASSERT_TRUE(Await(queue, &tag));
  call->Write(ToBuffer(StringField(7, "*")), &tag);
  ASSERT_TRUE(Await(queue, &tag));
  grpc::ByteBuffer reply;
  call->Read(&reply, &tag);
  ASSERT_TRUE(Await(queue, &tag));
  call->WritesDone(&tag);
  Await(queue, &tag);
  grpc::Status status;
  call->Finish(&status, &tag);
  Await(queue, &tag);
  EXPECT_TRUE(status.ok()) << status.error_message();

  std::set<std::string> services;
  google::protobuf::UnknownFieldSet response;
  ASSERT_TRUE(response.ParseFromString(ToString(reply)));
  for (int i = 0; i < response.field_count(); ++i) {
    if (response.field(i).number() != 6) continue;
    google::protobuf::UnknownFieldSet list;
    ASSERT_TRUE(list.ParseFromString(response.field(i).length_delimited()));
    for (int j = 0; j < list.field_count(); ++j) {
      google::protobuf::UnknownFieldSet service;
      ASSERT_TRUE(service.ParseFromString(list.field(j).length_delimited()));
      ASSERT_GE(service.field_count(), 1);
      services.insert(service.field(0).length_delimited());
    }
  }
  EXPECT_TRUE(services.count("motionq.v1.IngestService")) << services.size();
  EXPECT_TRUE(services.count("motionq.v1.QueryService"));
  EXPECT_TRUE(services.count("motionq.v1.AdminService"));
  EXPECT_TRUE(services.count("grpc.health.v1.Health"));
}

}  // namespace
}  // namespace motionq::server::testing
