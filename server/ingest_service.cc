#include "server/ingest_service.h"

#include <algorithm>

#include "server/grpc_status.h"
#include "server/internal/chunk_writer.h"
#include "server/internal/clip_stream.h"
#include "server/proto_convert.h"

namespace motionq::server {
namespace {

constexpr std::uint32_t kDefaultPageSize = 100;
constexpr std::uint32_t kMaxPageSize = 1000;

}  // namespace

grpc::Status IngestServiceImpl::RegisterSkeleton(grpc::ServerContext* context,
                                                 const v1::RegisterSkeletonRequest* request,
                                                 v1::RegisterSkeletonResponse* response) {
  auto registration = engine_.RegisterSkeleton(request->asf_text());
  if (!registration.ok()) return ToGrpcStatus(registration.status());
  response->set_skeleton_id(registration->id);
  response->set_created(registration->created);
  response->set_name(registration->name);
  response->set_channel_count(static_cast<std::uint32_t>(registration->channel_count));
  return grpc::Status::OK;
}

grpc::Status IngestServiceImpl::UploadClip(grpc::ServerContext* context,
                                           grpc::ServerReader<v1::UploadClipRequest>* stream,
                                           v1::UploadClipResponse* response) {
  v1::ClipMetadata metadata;
  ClipLabels labels;
  // Labels are checked as soon as the metadata is in, before megabytes of AMC are read.
  const auto check_labels = [&labels](const v1::ClipMetadata& metadata) {
    labels = {metadata.name(), metadata.label(), metadata.subject(),
              TagsFromProto(metadata.tags())};
    return engine::ValidateClipLabels(labels);
  };
  auto clip = internal::ReceiveClip<v1::UploadClipRequest>(
      context, stream, engine_, /*for_storage=*/true, &metadata, check_labels);
  if (!clip.ok()) return ToGrpcStatus(clip.status());
  // A client that gave up while the clip was being parsed does not get it stored.
  if (absl::Status live = internal::CallLiveness(context); !live.ok()) return ToGrpcStatus(live);

  auto stored = engine_.StoreClip(*std::move(clip), std::move(labels));
  if (!stored.ok()) return ToGrpcStatus(stored.status());
  response->set_clip_id(stored->clip_id);
  response->set_created(stored->created);
  response->set_frame_count(static_cast<std::uint32_t>(stored->frame_count));
  ToProto(stored->histogram, response->mutable_histogram());
  ToProto(stored->runs, response->mutable_symbols());
  response->set_codebook_version(stored->codebook_version);
  response->set_skeleton_id(stored->skeleton_id);
  response->set_fps(stored->fps);
  return grpc::Status::OK;
}

grpc::Status IngestServiceImpl::GetClip(grpc::ServerContext* context,
                                        const v1::GetClipRequest* request,
                                        v1::GetClipResponse* response) {
  auto clip = engine_.GetClip(request->clip_id(), /*with_runs=*/true);
  if (!clip.ok()) return ToGrpcStatus(clip.status());
  ToProto(*clip, response->mutable_clip());
  ToProto(clip->runs, response->mutable_symbols());
  return grpc::Status::OK;
}

grpc::Status IngestServiceImpl::ListClips(grpc::ServerContext* context,
                                          const v1::ListClipsRequest* request,
                                          v1::ListClipsResponse* response) {
  auto after_id = AfterIdOfPageToken(request->page_token());
  if (!after_id.ok()) return ToGrpcStatus(after_id.status());
  const std::uint32_t page_size =
      request->page_size() == 0 ? kDefaultPageSize : std::min(request->page_size(), kMaxPageSize);
  auto listing = engine_.ListClips(StorageFilterFromProto(request->filter()), *after_id,
                                   static_cast<int>(page_size));
  if (!listing.ok()) return ToGrpcStatus(listing.status());
  for (const engine::ClipDetails& clip : listing->clips) ToProto(clip, response->add_clips());
  response->set_next_page_token(PageTokenOf(listing->next_after_id));
  return grpc::Status::OK;
}

grpc::Status IngestServiceImpl::ExportClip(grpc::ServerContext* context,
                                           const v1::ExportClipRequest* request,
                                           grpc::ServerWriter<v1::ExportClipResponse>* writer) {
  auto format = ClipFormatFromProto(request->format());
  if (!format.ok()) return ToGrpcStatus(format.status());
  auto exported = engine_.ExportClip(request->clip_id(), *format);
  if (!exported.ok()) return ToGrpcStatus(exported.status());
  v1::ExportClipResponse message;
  v1::ExportedClip& header = *message.mutable_header();
  ToProto(exported->clip, header.mutable_clip());
  header.set_format(ClipFormatToProto(exported->format));
  header.set_size_bytes(static_cast<std::uint64_t>(exported->bytes.size()));
  header.set_sha256(exported->bytes.content_hash());
  if (!writer->Write(message)) return ToGrpcStatus(internal::WriteFailure(context));
  return ToGrpcStatus(
      internal::WriteChunks(context, writer, kExportChunkBytes,
                            [&bytes = exported->bytes](char* out, std::size_t capacity) {
                              return bytes.Read(out, capacity);
                            }));
}

grpc::Status IngestServiceImpl::GetSkeleton(grpc::ServerContext* context,
                                            const v1::GetSkeletonRequest* request,
                                            v1::GetSkeletonResponse* response) {
  auto skeleton = engine_.GetSkeleton(request->skeleton_id());
  if (!skeleton.ok()) return ToGrpcStatus(skeleton.status());
  response->set_skeleton_id(skeleton->id);
  response->set_name(skeleton->name);
  response->set_asf_text(skeleton->asf_text);
  response->set_format(ClipFormatToProto(engine::SkeletonFormatOf(skeleton->asf_text)));
  return grpc::Status::OK;
}

grpc::Status IngestServiceImpl::GetPoses(grpc::ServerContext* context,
                                         const v1::GetPosesRequest* request,
                                         v1::StickFigures* response) {
  constexpr int kDefaultPoses = 8;
  const int count = request->count() == 0
                        ? kDefaultPoses
                        : static_cast<int>(std::min<uint32_t>(request->count(), INT32_MAX));
  auto figures = engine_.GetPoses(request->clip_id(), count);
  if (!figures.ok()) return ToGrpcStatus(figures.status());
  ToProto(*figures, response);
  return grpc::Status::OK;
}

grpc::Status IngestServiceImpl::DeleteClip(grpc::ServerContext* context,
                                           const v1::DeleteClipRequest* request,
                                           v1::DeleteClipResponse* response) {
  return ToGrpcStatus(engine_.DeleteClip(request->clip_id()));
}

}  // namespace motionq::server
