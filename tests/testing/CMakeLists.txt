# The helpers every test folder shares: temporary folders, sample data and files, child
# processes of the built binaries, a motionq-server child process.
motionq_library(testing
  SRCS files.cc server_process.cc subprocess.cc temp_dir.cc
  DEPS motionq::util GTest::gtest)
target_compile_definitions(motionq_testing PRIVATE
  MOTIONQ_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  MOTIONQ_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  MOTIONQ_DEFAULT_CODEBOOK="${MOTIONQ_DEFAULT_CODEBOOK}")
