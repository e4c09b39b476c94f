# tests for util/
motionq_test(util_command_line_test SRCS command_line_test.cc DEPS motionq::command_line)
motionq_test(util_file_test SRCS file_test.cc DEPS motionq::util)
motionq_test(util_parallel_test SRCS parallel_test.cc DEPS motionq::util)
