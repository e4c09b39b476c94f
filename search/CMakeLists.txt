# The search library: the in-memory clip index and nearest-neighbour queries over it. No gRPC,
# no SQLite.
motionq_library(search
  SRCS
    clip_index.cc
  DEPS
    motionq::core
    absl::status
    absl::statusor
    absl::strings)
