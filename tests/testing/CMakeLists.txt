# The helpers every test folder shares: temporary folders, sample data and files, child
# processes of the built binaries, a motionq-server child process, an in-process server's log.
motionq_library(testing
  SRCS files.cc log_capture.cc server_process.cc subprocess.cc temp_dir.cc
  DEPS motionq::util GTest::gtest spdlog::spdlog)
target_compile_definitions(motionq_testing PRIVATE
  MOTIONQ_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  MOTIONQ_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  MOTIONQ_DEFAULT_CODEBOOK="${MOTIONQ_DEFAULT_CODEBOOK}")
