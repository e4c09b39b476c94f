// DTW distances of one query to kBatchLanes candidates at once, one candidate per vector lane:
// the recurrence's chain (each cell waits for the one to its left) then serves 16 candidates per
// step instead of one. Each lane computes exactly what core/dtw.cc's DtwDistance computes for its
// candidate (the same single-precision costs and double-precision sums, in the same order; cells
// outside a lane's band are +infinity), so every finite result has the same bits.
//
// Candidates of similar lengths share most of the columns a row visits; a batch of very
// different lengths still returns exact results, only with more masked work.
//
// ScreenBatch runs the same recurrence in single precision, with the Euclidean norm taken from
// the CPU's reciprocal square root estimate instead of a square root: twice as many lanes per
// register and no divider, about twice as fast. It only tells which candidates may be within
// their limit; BatchDtw then gives those their exact distances.
//
// Pure functions; per-thread scratch inside. BatchDtw gives the same bits on every instruction
// set; ScreenBatch's estimate is the CPU's own, so which candidates it keeps may differ from one
// CPU to another, never by dropping one that BatchDtw keeps. An instruction set the CPU lacks
// falls back to the baseline.
#ifndef MOTIONQ_SEARCH_INTERNAL_BATCH_DTW_H_
#define MOTIONQ_SEARCH_INTERNAL_BATCH_DTW_H_

#include <span>

#include "core/dtw.h"
#include "core/instruction_set.h"
#include "core/symbol.h"

namespace motionq::search::internal {

inline constexpr int kBatchLanes = 16;

template <typename Point>
struct BatchCandidate {
  std::span<const Point> points;         // not empty
  const BandWindows* windows = nullptr;  // DtwBand(query rows, points.size(), band)
  // Unnormalised: a lane is abandoned (+infinity) once its cost must exceed this.
  double abandon_above = 0;
};

// out[c] = DtwDistance(query, candidates[c].points, band) (normalised), or +infinity when it
// exceeds candidates[c].abandon_above / (n + m). At most kBatchLanes candidates.
void BatchDtw(std::span<const FeaturePoint> query,
              std::span<const BatchCandidate<FeaturePoint>> candidates, double* out,
              InstructionSet instruction_set = FastestInstructionSet());
void BatchDtw(std::span<const Symbol> query, std::span<const BatchCandidate<Symbol>> candidates,
              double* out, InstructionSet instruction_set = FastestInstructionSet());

// A cheaper first pass of the same recurrence: single-precision sums of costs from the
// reciprocal square root estimate, compared with each candidate's abandon_above widened by their
// worst error (at most about 0.1%). kept[c] is false only when BatchDtw would abandon candidate c;
// a candidate kept may still be abandoned there. At most kBatchLanes candidates.
void ScreenBatch(std::span<const FeaturePoint> query,
                 std::span<const BatchCandidate<FeaturePoint>> candidates, bool* kept,
                 InstructionSet instruction_set = FastestInstructionSet());
void ScreenBatch(std::span<const Symbol> query, std::span<const BatchCandidate<Symbol>> candidates,
                 bool* kept, InstructionSet instruction_set = FastestInstructionSet());

}  // namespace motionq::search::internal

#endif  // MOTIONQ_SEARCH_INTERNAL_BATCH_DTW_H_
