# util: foundations every layer may use, the client included; no other motionq library.

# The metric and re-ranking names (util/option_names.h): the standard library only.
motionq_library(option_names SRCS option_names.cc)

# The command-line layer of every binary (util/command_line.h).
motionq_library(command_line
  SRCS command_line.cc
  DEPS motionq::option_names CLI11::CLI11 absl::status absl::statusor absl::strings
       absl::str_format)

# Files, parallel-for and the status macros (util/file.h, util/parallel.h, util/status.h).
motionq_library(util
  SRCS file.cc parallel.cc
  DEPS absl::status absl::statusor absl::strings Threads::Threads)
