// motionq.v1.AdminService over a MotionEngine: request validation and proto conversion only.
// Backup copies the database while it serves (engine Backup), then streams the copy in chunks
// of kBackupChunkBytes; it logs when the copy is ready and when it was sent.
//
// Thread safety: as IngestServiceImpl. The engine must outlive the service.
#ifndef MOTIONQ_SERVER_ADMIN_SERVICE_H_
#define MOTIONQ_SERVER_ADMIN_SERVICE_H_

#include "engine/motion_engine.h"
#include "motionq/v1/admin.grpc.pb.h"

namespace motionq::server {

inline constexpr std::size_t kBackupChunkBytes = 1 << 20;

class AdminServiceImpl final : public v1::AdminService::Service {
 public:
  explicit AdminServiceImpl(engine::MotionEngine* engine) : engine_(*engine) {}

  grpc::Status TrainCodebook(grpc::ServerContext* context, const v1::TrainCodebookRequest* request,
                             v1::TrainCodebookResponse* response) override;
  grpc::Status GetStats(grpc::ServerContext* context, const v1::GetStatsRequest* request,
                        v1::GetStatsResponse* response) override;
  grpc::Status Backup(grpc::ServerContext* context, const v1::BackupRequest* request,
                      grpc::ServerWriter<v1::BackupResponse>* writer) override;

 private:
  engine::MotionEngine& engine_;
};

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_ADMIN_SERVICE_H_
