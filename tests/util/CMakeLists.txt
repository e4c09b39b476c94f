# tests for util/
motionq_test(util_command_line_test SRCS command_line_test.cc DEPS motionq::command_line)
