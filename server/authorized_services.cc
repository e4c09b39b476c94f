#include "server/authorized_services.h"

namespace motionq::server {
namespace {

// Runs `call` only when the caller's token grants `role`.
template <typename Call>
grpc::Status IfAuthorized(grpc::ServerContext* context, const TokenTable& tokens, Role role,
                          Call call) {
  grpc::Status status = Authorize(*context, tokens, role);
  if (!status.ok()) return status;
  return call();
}

}  // namespace

grpc::Status AuthorizedIngestService::RegisterSkeleton(grpc::ServerContext* context,
                                                       const v1::RegisterSkeletonRequest* request,
                                                       v1::RegisterSkeletonResponse* response) {
  return IfAuthorized(context, tokens_, Role::kWrite,
                      [&] { return inner_.RegisterSkeleton(context, request, response); });
}

grpc::Status AuthorizedIngestService::UploadClip(grpc::ServerContext* context,
                                                 grpc::ServerReader<v1::UploadClipRequest>* stream,
                                                 v1::UploadClipResponse* response) {
  return IfAuthorized(context, tokens_, Role::kWrite,
                      [&] { return inner_.UploadClip(context, stream, response); });
}

grpc::Status AuthorizedIngestService::GetClip(grpc::ServerContext* context,
                                              const v1::GetClipRequest* request,
                                              v1::GetClipResponse* response) {
  return IfAuthorized(context, tokens_, Role::kRead,
                      [&] { return inner_.GetClip(context, request, response); });
}

grpc::Status AuthorizedIngestService::ListClips(grpc::ServerContext* context,
                                                const v1::ListClipsRequest* request,
                                                v1::ListClipsResponse* response) {
  return IfAuthorized(context, tokens_, Role::kRead,
                      [&] { return inner_.ListClips(context, request, response); });
}

grpc::Status AuthorizedIngestService::DeleteClip(grpc::ServerContext* context,
                                                 const v1::DeleteClipRequest* request,
                                                 v1::DeleteClipResponse* response) {
  return IfAuthorized(context, tokens_, Role::kWrite,
                      [&] { return inner_.DeleteClip(context, request, response); });
}

grpc::Status AuthorizedQueryService::SearchById(grpc::ServerContext* context,
                                                const v1::SearchByIdRequest* request,
                                                v1::SearchResponse* response) {
  return IfAuthorized(context, tokens_, Role::kRead,
                      [&] { return inner_.SearchById(context, request, response); });
}

grpc::Status AuthorizedQueryService::SearchByExample(
    grpc::ServerContext* context, grpc::ServerReader<v1::SearchByExampleRequest>* stream,
    v1::SearchResponse* response) {
  return IfAuthorized(context, tokens_, Role::kRead,
                      [&] { return inner_.SearchByExample(context, stream, response); });
}

grpc::Status AuthorizedAdminService::TrainCodebook(grpc::ServerContext* context,
                                                   const v1::TrainCodebookRequest* request,
                                                   v1::TrainCodebookResponse* response) {
  return IfAuthorized(context, tokens_, Role::kWrite,
                      [&] { return inner_.TrainCodebook(context, request, response); });
}

grpc::Status AuthorizedAdminService::GetStats(grpc::ServerContext* context,
                                              const v1::GetStatsRequest* request,
                                              v1::GetStatsResponse* response) {
  return IfAuthorized(context, tokens_, Role::kWrite,
                      [&] { return inner_.GetStats(context, request, response); });
}

}  // namespace motionq::server
