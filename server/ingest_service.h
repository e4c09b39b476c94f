// motionq.v1.IngestService over a MotionEngine: request validation and proto conversion only.
// ExportClip streams the clip in chunks of kExportChunkBytes, expanded from the stored copy as
// they are sent, so an export never holds the clip whole; a client that stops reading only
// stalls its own call.
//
// Thread safety: gRPC calls the handlers from many threads; the engine is thread-safe and the
// service holds no other state. The engine must outlive the service.
#ifndef MOTIONQ_SERVER_INGEST_SERVICE_H_
#define MOTIONQ_SERVER_INGEST_SERVICE_H_

#include "engine/motion_engine.h"
#include "motionq/v1/ingest.grpc.pb.h"

namespace motionq::server {

// Bytes per ExportClip chunk message: large enough that per-message costs vanish against the
// copy, well under any client's 4 MiB default receive limit.
inline constexpr std::size_t kExportChunkBytes = 1 << 20;

class IngestServiceImpl final : public v1::IngestService::Service {
 public:
  explicit IngestServiceImpl(engine::MotionEngine* engine) : engine_(*engine) {}

  grpc::Status RegisterSkeleton(grpc::ServerContext* context,
                                const v1::RegisterSkeletonRequest* request,
                                v1::RegisterSkeletonResponse* response) override;
  grpc::Status UploadClip(grpc::ServerContext* context,
                          grpc::ServerReader<v1::UploadClipRequest>* stream,
                          v1::UploadClipResponse* response) override;
  grpc::Status GetClip(grpc::ServerContext* context, const v1::GetClipRequest* request,
                       v1::GetClipResponse* response) override;
  grpc::Status ListClips(grpc::ServerContext* context, const v1::ListClipsRequest* request,
                         v1::ListClipsResponse* response) override;
  grpc::Status DeleteClip(grpc::ServerContext* context, const v1::DeleteClipRequest* request,
                          v1::DeleteClipResponse* response) override;
  grpc::Status ExportClip(grpc::ServerContext* context, const v1::ExportClipRequest* request,
                          grpc::ServerWriter<v1::ExportClipResponse>* writer) override;
  grpc::Status GetSkeleton(grpc::ServerContext* context, const v1::GetSkeletonRequest* request,
                           v1::GetSkeletonResponse* response) override;
  grpc::Status GetPoses(grpc::ServerContext* context, const v1::GetPosesRequest* request,
                        v1::StickFigures* response) override;

 private:
  engine::MotionEngine& engine_;
};

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_INGEST_SERVICE_H_
