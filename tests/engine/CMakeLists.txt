# tests for engine/
motionq_test(engine_segment_times_test SRCS internal/segment_times_test.cc DEPS motionq::engine)
