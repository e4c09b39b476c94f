// Sends a file-shaped server stream (ExportClip, Backup): messages whose `chunk` field carries
// the next bytes, read a chunk at a time from a source so the whole file is never in memory.
//
// Cancellation and deadlines are checked before every chunk; a client that stops reading
// blocks only its own call (gRPC's flow control holds the Write).
#ifndef MOTIONQ_SERVER_INTERNAL_CHUNK_WRITER_H_
#define MOTIONQ_SERVER_INTERNAL_CHUNK_WRITER_H_

#include <grpcpp/server_context.h>
#include <grpcpp/support/sync_stream.h>

#include <cstddef>
#include <string>

#include "absl/status/status.h"
#include "server/internal/clip_stream.h"
#include "util/status.h"

namespace motionq::server::internal {

// Why a server stream's Write failed: the call is over for the client (CANCELLED or
// DEADLINE_EXCEEDED), or the stream broke under it (CANCELLED too).
inline absl::Status WriteFailure(grpc::ServerContext* context) {
  absl::Status live = CallLiveness(context);
  return live.ok() ? absl::CancelledError("the stream to the client broke") : live;
}

// Sends chunks of up to `chunk_bytes` from `read(char* out, std::size_t capacity)`, which
// returns absl::StatusOr<std::size_t> (0 at the end), until it returns 0 or fails.
template <typename Response, typename Read>
absl::Status WriteChunks(grpc::ServerContext* context, grpc::ServerWriter<Response>* writer,
                         std::size_t chunk_bytes, Read read) {
  Response message;
  std::string& chunk = *message.mutable_chunk();
  while (true) {
    MOTIONQ_RETURN_IF_ERROR(CallLiveness(context));
    chunk.resize(chunk_bytes);
    MOTIONQ_ASSIGN_OR_RETURN(const std::size_t size, read(chunk.data(), chunk.size()));
    if (size == 0) return absl::OkStatus();
    chunk.resize(size);
    if (!writer->Write(message)) return WriteFailure(context);
  }
}

}  // namespace motionq::server::internal

#endif  // MOTIONQ_SERVER_INTERNAL_CHUNK_WRITER_H_
