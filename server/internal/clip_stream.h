// Reads an upload-shaped client stream (UploadClip, SearchByExample): one metadata message, then
// the chunks of an AMC or BVH file, into an AssembledClip. Shared by the ingest and query services.
//
// Cancellation and deadlines are checked before every message, so a client that gives up stops
// the work promptly; the clip is only ever stored by the caller, after this returns OK.
#ifndef MOTIONQ_SERVER_INTERNAL_CLIP_STREAM_H_
#define MOTIONQ_SERVER_INTERNAL_CLIP_STREAM_H_

#include <grpcpp/server_context.h>
#include <grpcpp/support/sync_stream.h>

#include <chrono>
#include <functional>
#include <type_traits>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "engine/motion_engine.h"
#include "util/status.h"

namespace motionq::server::internal {

// CANCELLED or DEADLINE_EXCEEDED once the call is over for the client; OK otherwise.
inline absl::Status CallLiveness(grpc::ServerContext* context) {
  if (!context->IsCancelled()) return absl::OkStatus();
  if (context->deadline() <= std::chrono::system_clock::now()) {
    return absl::DeadlineExceededError("the deadline expired before the upload completed");
  }
  return absl::CancelledError("the client cancelled the call");
}

// A BVH file holds its skeleton and frame rate; an AMC clip needs a skeleton.
template <typename Metadata>
absl::StatusOr<engine::ClipAssembler> StartAssembler(engine::MotionEngine& engine,
                                                     const Metadata& metadata, bool for_storage) {
  if (metadata.format() == v1::CLIP_FORMAT_BVH) {
    if (metadata.skeleton_case() != Metadata::SKELETON_NOT_SET) {
      return absl::InvalidArgumentError(
          "a BVH clip holds its own skeleton: leave skeleton_id and asf_text unset");
    }
    if (metadata.fps() != 0) {
      return absl::InvalidArgumentError(
          "a BVH clip's frame rate is its Frame Time: leave fps at 0");
    }
    return engine.StartBvhClip(metadata.name(), for_storage);
  }
  if (metadata.format() != v1::CLIP_FORMAT_AMC &&
      metadata.format() != v1::CLIP_FORMAT_UNSPECIFIED) {
    return absl::InvalidArgumentError(
        absl::StrCat("unknown clip format ", static_cast<int>(metadata.format())));
  }
  std::shared_ptr<const engine::ResolvedSkeleton> skeleton;
  switch (metadata.skeleton_case()) {
    case Metadata::kSkeletonId: {
      MOTIONQ_ASSIGN_OR_RETURN(skeleton, engine.SkeletonById(metadata.skeleton_id()));
      break;
    }
    case Metadata::kAsfText: {
      MOTIONQ_ASSIGN_OR_RETURN(skeleton, engine.ParseSkeleton(metadata.asf_text()));
      break;
    }
    default:
      return absl::InvalidArgumentError("metadata must give skeleton_id or asf_text");
  }
  return engine.StartClip(std::move(skeleton), metadata.name(), metadata.fps(), for_storage);
}

template <typename Request>
using MetadataOf = std::decay_t<decltype(std::declval<const Request&>().metadata())>;

// Reads the whole stream. `metadata` receives the first message's metadata, which
// `check_metadata` vets before any AMC chunk is read.
template <typename Request>
absl::StatusOr<engine::AssembledClip> ReceiveClip(
    grpc::ServerContext* context, grpc::ServerReaderInterface<Request>* stream,
    engine::MotionEngine& engine, bool for_storage, MetadataOf<Request>* metadata,
    const std::function<absl::Status(const MetadataOf<Request>&)>& check_metadata) {
  Request request;
  MOTIONQ_RETURN_IF_ERROR(CallLiveness(context));
  if (!stream->Read(&request)) {
    MOTIONQ_RETURN_IF_ERROR(CallLiveness(context));
    return absl::InvalidArgumentError("empty stream: the first message must carry metadata");
  }
  if (request.payload_case() != Request::kMetadata) {
    return absl::InvalidArgumentError("the first message must carry metadata");
  }
  *metadata = std::move(*request.mutable_metadata());
  MOTIONQ_RETURN_IF_ERROR(check_metadata(*metadata));

  MOTIONQ_ASSIGN_OR_RETURN(engine::ClipAssembler assembler,
                           StartAssembler(engine, *metadata, for_storage));

  for (int message = 2;; ++message) {
    MOTIONQ_RETURN_IF_ERROR(CallLiveness(context));
    if (!stream->Read(&request)) break;
    if (request.payload_case() != Request::kAmcChunk) {
      return absl::InvalidArgumentError(
          absl::StrCat("message ", message, ": expected a chunk of the file after the metadata"));
    }
    MOTIONQ_RETURN_IF_ERROR(assembler.Feed(std::move(*request.mutable_amc_chunk())));
  }
  MOTIONQ_RETURN_IF_ERROR(CallLiveness(context));
  return assembler.Finish();
}

}  // namespace motionq::server::internal

#endif  // MOTIONQ_SERVER_INTERNAL_CLIP_STREAM_H_
