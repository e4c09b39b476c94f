# tests for search/
motionq_test(search_clip_index_test SRCS clip_index_test.cc DEPS motionq::search)
