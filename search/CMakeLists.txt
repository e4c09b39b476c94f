# The search library: the in-memory clip index and nearest-neighbour queries over it (histogram
# k-NN, exact and approximate DTW). No gRPC, no SQLite.
motionq_library(search
  SRCS
    clip_index.cc
    internal/batch_dtw.cc
    indexed_clip.cc
    internal/exact_dtw_search.cc
    internal/range_boxes.cc
    internal/segment_summaries.cc
    internal/subsequence_dtw.cc
    query.cc
    subsequence_search.cc
  DEPS
    motionq::core
    motionq::option_names
    motionq::util
    absl::status
    absl::statusor
    absl::strings)
# The summary kernel's square roots vectorise only without errno (its arguments are never
# negative); it rounds alike on every instruction set (no FMA contraction). The batched DTW must
# round exactly as core/dtw.cc does (built the same way): no FMA contraction.
# Both kernels pass vectors between always-inlined helpers, which GCC notes (-Wpsabi) though no
# such call remains.
set_source_files_properties(internal/segment_summaries.cc PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-ffp-contract=off;-Wno-psabi")
# The segment search's costs must round as core/dtw.cc's (no FMA contraction); their loop
# vectorises only without errno and under the dynamic cost model (it needs an alias check).
set_source_files_properties(internal/subsequence_dtw.cc PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-ffp-contract=off;-fvect-cost-model=dynamic")
set_source_files_properties(internal/batch_dtw.cc PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off;-Wno-psabi")
