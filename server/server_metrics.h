// The page motionq-server's /metrics endpoint answers (server/metrics/metrics_endpoint.h): the
// RPC families of server/metrics/rpc_metrics.h, the process_* families of
// server/metrics/process_metrics.h, and the server's own figures:
//
//   motionq_clips_indexed               gauge    clips in the search index
//   motionq_codebook_active_version     gauge    version of the active codebook
//   motionq_database_size_bytes         gauge    database file + write-ahead log
//   motionq_uploads_total               counter  clips stored (or found stored) by UploadClip
//   motionq_upload_bytes_total          counter  their AMC bytes
//   motionq_upload_frames_total         counter  their AMC frames
//   motionq_clip_streams_in_flight      gauge    uploads and searches by example being received
//   motionq_clip_streams_limit          gauge    --max-concurrent-uploads
//   motionq_build_info{version}         gauge    always 1
//
// Thread-safe: reads atomics, the index and the file sizes; takes no writer lock.
#ifndef MOTIONQ_SERVER_SERVER_METRICS_H_
#define MOTIONQ_SERVER_SERVER_METRICS_H_

#include <string>

#include "engine/motion_engine.h"
#include "server/metrics/rpc_metrics.h"
#include "server/upload_admission.h"

namespace motionq::server {

std::string RenderServerMetrics(const metrics::RpcMetrics& rpcs, const engine::MotionEngine& engine,
                                const UploadAdmission& uploads);

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_SERVER_METRICS_H_
