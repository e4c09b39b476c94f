#include "server/query_service.h"

#include "server/grpc_status.h"
#include "server/internal/clip_stream.h"
#include "server/proto_convert.h"

namespace motionq::server {

namespace {

grpc::Status AnswerSearchById(engine::MotionEngine& engine, const v1::SearchByIdRequest& request,
                              v1::SearchResponse* response) {
  auto params = SearchParamsFromProto(request.options());
  if (!params.ok()) return ToGrpcStatus(params.status());
  auto result = engine.SearchById(request.clip_id(), *params);
  if (!result.ok()) return ToGrpcStatus(result.status());
  ToProto(*result, *params, response);
  return grpc::Status::OK;
}

}  // namespace

grpc::ServerUnaryReactor* QueryServiceImpl::SearchById(grpc::CallbackServerContext* context,
                                                       const v1::SearchByIdRequest* request,
                                                       v1::SearchResponse* response) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(AnswerSearchById(engine_, *request, response));
  return reactor;
}

grpc::Status QueryServiceImpl::SearchByExample(
    grpc::ServerContext* context, grpc::ServerReader<v1::SearchByExampleRequest>* stream,
    v1::SearchResponse* response) {
  v1::ExampleMetadata metadata;
  engine::SearchParams params;
  const auto check_options = [&params](const v1::ExampleMetadata& metadata) {
    auto parsed = SearchParamsFromProto(metadata.options());
    if (!parsed.ok()) return parsed.status();
    params = *std::move(parsed);
    return SetQueryPoses(metadata.query_poses(), params);
  };
  auto example = internal::ReceiveClip<v1::SearchByExampleRequest>(
      context, stream, engine_, /*for_storage=*/false, &metadata, check_options);
  if (!example.ok()) return ToGrpcStatus(example.status());
  auto result = engine_.SearchByExample(*example, params);
  if (!result.ok()) return ToGrpcStatus(result.status());
  ToProto(*result, params, response);
  return grpc::Status::OK;
}

grpc::Status QueryServiceImpl::FindSegments(grpc::ServerContext* context,
                                            const v1::FindSegmentsRequest* request,
                                            v1::FindSegmentsResponse* response) {
  auto options = SegmentOptionsFromProto(request->options());
  if (!options.ok()) return ToGrpcStatus(options.status());
  engine::SegmentQueryRange range;
  if (request->has_from_seconds()) range.from_seconds = request->from_seconds();
  if (request->has_to_seconds()) range.to_seconds = request->to_seconds();
  auto result = engine_.FindSegments(request->clip_id(), range, *options);
  if (!result.ok()) return ToGrpcStatus(result.status());
  ToProto(*result, response);
  return grpc::Status::OK;
}

grpc::Status QueryServiceImpl::FindSegmentsByExample(
    grpc::ServerContext* context, grpc::ServerReader<v1::FindSegmentsByExampleRequest>* stream,
    v1::FindSegmentsResponse* response) {
  v1::SegmentExampleMetadata metadata;
  search::SegmentSearchOptions options;
  const auto check_options = [&options](const v1::SegmentExampleMetadata& metadata) {
    auto parsed = SegmentOptionsFromProto(metadata.options());
    if (!parsed.ok()) return parsed.status();
    options = *std::move(parsed);
    return absl::OkStatus();
  };
  auto example = internal::ReceiveClip<v1::FindSegmentsByExampleRequest>(
      context, stream, engine_, /*for_storage=*/false, &metadata, check_options);
  if (!example.ok()) return ToGrpcStatus(example.status());
  auto result = engine_.FindSegmentsByExample(*example, options);
  if (!result.ok()) return ToGrpcStatus(result.status());
  ToProto(*result, response);
  return grpc::Status::OK;
}

}  // namespace motionq::server
