# tests for search/
motionq_test(search_clip_index_test SRCS clip_index_test.cc DEPS motionq::search)
motionq_test(search_segment_summaries_test SRCS internal/segment_summaries_test.cc
  DEPS motionq::search)
motionq_test(search_dtw_search_test SRCS dtw_search_test.cc DEPS motionq::search)
motionq_test(search_batch_dtw_test SRCS internal/batch_dtw_test.cc DEPS motionq::search)
motionq_test(search_cross_format_retrieval_test SRCS cross_format_retrieval_test.cc
  DEPS motionq::search)
motionq_test(search_subsequence_search_test SRCS subsequence_search_test.cc DEPS motionq::search)
