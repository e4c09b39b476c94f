# The motion engine: the database, the active codebook and the in-memory search index kept
# consistent, ingest and search as the services need them, without gRPC.
motionq_library(engine
  SRCS
    internal/amc_encoding_thread.cc
    internal/segment_times.cc
    motion_engine.cc
  DEPS
    motionq::core
    motionq::search
    motionq::storage
    absl::status
    absl::statusor
    absl::strings)
