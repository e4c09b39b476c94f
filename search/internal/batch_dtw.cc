#include "search/internal/batch_dtw.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "core/internal/semantic_cube.h"
#include "search/internal/lane_vectors.h"

namespace motionq::search::internal {
namespace {

constexpr int kLanes = kBatchLanes;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// One batch laid out lane-minor ([row or column][lane]) for the kernel. The candidates' points are
// transposed as the rows reach their columns, and their windows read row by row, so a batch
// whose lanes are abandoned early costs little to set up.
struct Batch {
  int n = 0;                                    // query rows
  int columns = 0;                              // the longest candidate's windows
  std::vector<float> query;                     // [n][3]
  std::vector<float> points;                    // [columns][3][kLanes], valid below `ready`
  int ready = 0;                                // columns transposed
  void (*transpose)(Batch&, int from, int to);  // writes columns [from, to) of `points`
  const void* lane_points[kLanes] = {};         // each lane's candidate points
  // Each lane's windows by row (DtwBand's lo and hi); null for an unused lane.
  const int* window_lo[kLanes] = {};
  const int* window_hi[kLanes] = {};
  double abandon[kLanes] = {};
  std::int32_t length[kLanes] = {};                    // 0 for an unused lane
  std::vector<double> previous, current;               // [columns + 1][kLanes], column j at j + 1
  std::vector<float> screen_previous, screen_current;  // the same, for the screen
};

// Every cost the screen adds is at most this much above the exact one (rsqrtps' relative error,
// 1.5 * 2^-12, and the roundings around it).
constexpr double kScreenCostSlack = 0x1p-10;

// What a lane's screen sum may exceed its exact sum by: the costs' slack, and a rounding of
// 2^-24 in each of the n + m additions of a path (with room to spare); a screen that only drops
// lanes above abandon_above times this never drops one the exact sums would keep.
double ScreenSlack(int n, int m) {
  return (1 + kScreenCostSlack) * (1 + 4 * (double(n) + double(m) + 1) * 0x1p-24);
}

// The local costs of row i's cells in column j for every lane. Exact (T = double): in single
// precision as core/dtw.cc computes them (L1 norm for symbols, Euclidean for features), widened
// to double. Screen (T = float): the L1 norm as it is, the Euclidean norm x / sqrt(x) from the
// reciprocal square root estimate, at most kScreenCostSlack above the exact cost (and 0 at 0).
// +infinity outside a lane's window, so that such cells are +infinity without a select in the
// recurrence (infinity plus anything here is infinity). Always inlined, so that it is compiled
// for the instruction set of the kernel that calls it.
template <bool kL1, typename T, int kBytes>
struct RowCosts {
  using Cells = Lanes<T, kLanes, kBytes>;
  using Indices = Lanes<std::int32_t, kLanes, kBytes>;
  float q0, q1, q2;  // the query's row
  const float* points;
  const std::int32_t *lo, *hi;

  template <bool kMasked>
  [[gnu::always_inline]] inline Cells At(int j) const {
    const float* x = points + static_cast<std::size_t>(j) * 3 * kLanes;
    if constexpr (std::is_same_v<T, float>) {
      const Cells d0 = Cells::All(q0) - Cells::Load(x);
      const Cells d1 = Cells::All(q1) - Cells::Load(x + kLanes);
      const Cells d2 = Cells::All(q2) - Cells::Load(x + 2 * kLanes);
      Cells cost;
      if constexpr (kL1) {
        const Cells zero = Cells::All(0);
        cost = Max(d0, zero - d0) + Max(d1, zero - d1) + Max(d2, zero - d2);
      } else {
        const Cells squared = d0 * d0 + d1 * d1 + d2 * d2;
        // x / sqrt(x + 1e-30) is at most sqrt(x), and 0 at 0.
        cost = squared * RsqrtEstimate(squared + Cells::All(1e-30f));
      }
      if constexpr (!kMasked) return cost;
      const Indices column = Indices::All(j);
      const Indices outside = (column - Indices::Load(lo)) | (Indices::Load(hi) - column);
      return WhereNegative(outside, Cells::All(std::numeric_limits<float>::infinity()), cost);
    } else {
      alignas(64) float single[kLanes];
      for (int l = 0; l < kLanes; ++l) {
        const float d0 = q0 - x[l], d1 = q1 - x[kLanes + l], d2 = q2 - x[2 * kLanes + l];
        single[l] = kL1 ? std::abs(d0) + std::abs(d1) + std::abs(d2)
                        : std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
      }
      if constexpr (kMasked) {
        for (int l = 0; l < kLanes; ++l) {
          const std::int32_t outside = (j - lo[l]) | (hi[l] - j);  // negative outside [lo, hi]
          single[l] = outside < 0 ? std::numeric_limits<float>::infinity() : single[l];
        }
      }
      alignas(64) double cost[kLanes];
      for (int l = 0; l < kLanes; ++l) cost[l] = single[l];
      return Cells::Load(cost);
    }
  }
};

// Cell j of a row: the cheapest of the cells above, diagonally above and left, plus its cost.
template <typename Cells>
[[gnu::always_inline]] inline void Step(const Cells& cost, const typename Cells::Scalar* above,
                                        typename Cells::Scalar* at, Cells& left, Cells& row_min) {
  left = Min(Min(Cells::Load(above), Cells::Load(above - kLanes)), left) + cost;
  left.Store(at);
  row_min = Min(row_min, left);
}

// One row's cells of every lane, in vector registers of kBytes: exact sums in double (T =
// double), or the screen's in float (T = float), which returns +infinity only for lanes whose
// exact distance exceeds their limit and a finite value of no meaning for the others.
template <bool kL1, int kBytes, typename T>
[[gnu::always_inline]] inline void RunBatch(Batch& batch, double* out) {
  using Cells = Lanes<T, kLanes, kBytes>;
  constexpr bool kScreen = std::is_same_v<T, float>;
  const int n = batch.n;
  T* previous;
  T* current;
  if constexpr (kScreen) {
    previous = batch.screen_previous.data();
    current = batch.screen_current.data();
  } else {
    previous = batch.previous.data();
    current = batch.current.data();
  }
  double limit[kLanes];
  for (int l = 0; l < kLanes; ++l) {
    limit[l] = kScreen ? batch.abandon[l] * ScreenSlack(n, batch.length[l]) : batch.abandon[l];
  }
  const Cells infinity = Cells::All(std::numeric_limits<T>::infinity());
  const auto cell = [](T* row, int j) { return row + static_cast<std::size_t>(j + 1) * kLanes; };
  const auto mark_outside = [&](T* row, int j) { infinity.Store(cell(row, j)); };
  bool alive[kLanes];
  int alive_count = 0;
  for (int l = 0; l < kLanes; ++l) alive_count += (alive[l] = batch.length[l] > 0);
  // Row i's windows; a lane out of the race has an empty one. Of the columns they span, `first`
  // to `last`, `first` only moves right as i grows; `last` falls back when lanes drop out.
  alignas(64) std::int32_t lo[kLanes], hi[kLanes];
  // Columns from `inner` to `inner_last` lie in every live lane's window, and need no mask.
  int first = 0, last = -1, inner = 0, inner_last = -1;
  const auto windows_of_row = [&](int i) __attribute__((always_inline)) {
    // In locals, which the compiler keeps in registers.
    int row_first = batch.columns, row_last = -1, row_inner = -1, row_inner_last = batch.columns;
    for (int l = 0; l < kLanes; ++l) {
      const std::int32_t lane_lo = alive[l] ? batch.window_lo[l][i] : 1;
      const std::int32_t lane_hi = alive[l] ? batch.window_hi[l][i] : 0;
      lo[l] = lane_lo;
      hi[l] = lane_hi;
      if (alive[l]) {
        row_first = std::min(row_first, lane_lo);
        row_last = std::max(row_last, lane_hi);
        row_inner = std::max(row_inner, lane_lo);
        row_inner_last = std::min(row_inner_last, lane_hi);
      }
    }
    if (row_inner > row_inner_last) {
      row_inner = row_last + 1;
      row_inner_last = row_last;
    }
    first = row_first;
    last = row_last;
    inner = row_inner;
    inner_last = row_inner_last;
    if (last >= batch.ready) {
      const int to = std::min(batch.columns, std::max(last + 1, batch.ready + 2 * kLanes));
      batch.transpose(batch, batch.ready, to);
      batch.ready = to;
    }
  };
  const auto costs_of_row = [&](int i) {
    const float* q = batch.query.data() + 3 * static_cast<std::size_t>(i);
    return RowCosts<kL1, T, kBytes>{q[0], q[1], q[2], batch.points.data(), lo, hi};
  };
  const auto abandon_lanes_above = [&](const T* minimum) {
    for (int l = 0; l < kLanes; ++l) {
      if (alive[l] && minimum[l] > limit[l]) {
        alive[l] = false;
        --alive_count;
      }
    }
  };

  // Row 0: each lane's path runs along it up to its window's end.
  mark_outside(previous, -1);
  mark_outside(current, -1);
  windows_of_row(0);
  {
    const auto costs = costs_of_row(0);
    Cells sum = Cells::All(0);
    for (int j = 0; j <= last; ++j) {
      sum = sum + costs.template At<true>(j);
      sum.Store(cell(previous, j));
    }
    abandon_lanes_above(cell(previous, 0));
  }
  int computed_last = last;  // of the row in `previous`
  for (int i = 1; i < n && alive_count > 0; ++i) {
    windows_of_row(i);
    // Of the row above, this row reads the cells from its diagonal left of `first` to `last`;
    // those the row above did not compute are +infinity.
    mark_outside(current, first - 1);
    for (int j = computed_last + 1; j <= last; ++j) mark_outside(previous, j);
    // Each vector of lanes is an independent chain.
    Cells left = infinity, row_min = infinity;
    const auto costs = costs_of_row(i);
    for (int j = first; j < inner; ++j) {
      Step(costs.template At<true>(j), cell(previous, j), cell(current, j), left, row_min);
    }
    for (int j = inner; j <= inner_last; ++j) {
      Step(costs.template At<false>(j), cell(previous, j), cell(current, j), left, row_min);
    }
    for (int j = inner_last + 1; j <= last; ++j) {
      Step(costs.template At<true>(j), cell(previous, j), cell(current, j), left, row_min);
    }
    alignas(64) T minimum[kLanes];
    row_min.Store(minimum);
    abandon_lanes_above(minimum);
    computed_last = last;
    std::swap(previous, current);
  }
  for (int l = 0; l < kLanes; ++l) {
    const int m = batch.length[l];
    if (m == 0) continue;
    const double total = alive[l] ? cell(previous, m - 1)[l] : kInfinity;
    out[l] = total > limit[l] ? kInfinity : total / (n + m);
  }
}

// The kernel compiled for each instruction set, with its register width.
template <bool kL1, typename T>
[[gnu::target("avx512f")]] void RunBatchAvx512(Batch& batch, double* out) {
  RunBatch<kL1, RegisterBytes(InstructionSet::kAvx512), T>(batch, out);
}
template <bool kL1, typename T>
[[gnu::target("avx2")]] void RunBatchAvx2(Batch& batch, double* out) {
  RunBatch<kL1, RegisterBytes(InstructionSet::kAvx2), T>(batch, out);
}
template <bool kL1, typename T>
void RunBatchBaseline(Batch& batch, double* out) {
  RunBatch<kL1, RegisterBytes(InstructionSet::kBaseline), T>(batch, out);
}

template <bool kL1, typename T>
void RunBatchOn(InstructionSet instruction_set, Batch& batch, double* out) {
  using Kernel = void (*)(Batch&, double*);
  KernelFor<Kernel>(instruction_set, RunBatchBaseline<kL1, T>, RunBatchAvx2<kL1, T>,
                    RunBatchAvx512<kL1, T>)(batch, out);
}

template <typename Points, typename Point>
void Transpose(Batch& batch, int from, int to) {
  for (int l = 0; l < kLanes; ++l) {
    const Point* points = static_cast<const Point*>(batch.lane_points[l]);
    float* at = batch.points.data() + static_cast<std::size_t>(from) * 3 * kLanes + l;
    const int inside = std::clamp(batch.length[l], from, to);
    for (int j = from; j < inside; ++j, at += 3 * kLanes) {
      for (int d = 0; d < 3; ++d) at[d * kLanes] = Points::Coordinate(points[j], d);
    }
    for (int j = inside; j < to; ++j, at += 3 * kLanes) {
      for (int d = 0; d < 3; ++d) at[d * kLanes] = 0.0f;
    }
  }
}

template <typename Points, typename Point>
void Prepare(std::span<const Point> query, std::span<const BatchCandidate<Point>> candidates,
             Batch& batch) {
  const int n = static_cast<int>(query.size());
  int columns = 0;
  for (const auto& candidate : candidates) {
    columns = std::max(columns, static_cast<int>(candidate.points.size()));
  }
  batch.n = n;
  batch.columns = columns;
  batch.query.resize(3 * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) batch.query[3 * i + d] = Points::Coordinate(query[i], d);
  }
  batch.points.resize(static_cast<std::size_t>(columns) * 3 * kLanes);
  batch.ready = 0;
  batch.transpose = &Transpose<Points, Point>;
  for (int l = 0; l < kLanes; ++l) {
    const bool used = l < static_cast<int>(candidates.size());
    batch.lane_points[l] = used ? candidates[l].points.data() : nullptr;
    batch.window_lo[l] = used ? candidates[l].windows->lo.data() : nullptr;
    batch.window_hi[l] = used ? candidates[l].windows->hi.data() : nullptr;
    batch.abandon[l] = used ? candidates[l].abandon_above : -1.0;
    batch.length[l] = used ? static_cast<std::int32_t>(candidates[l].points.size()) : 0;
  }
  // Cells are written before they are read (RunBatch marks the ones outside a row).
  batch.previous.resize(static_cast<std::size_t>(columns + 1) * kLanes);
  batch.current.resize(batch.previous.size());
  batch.screen_previous.resize(batch.previous.size());
  batch.screen_current.resize(batch.previous.size());
}

struct FeatureCoordinates {
  static float Coordinate(const FeaturePoint& p, int d) { return p[d]; }
};
struct SymbolCoordinates {
  static float Coordinate(Symbol s, int d) { return motionq::internal::SymbolPartValue(s, d); }
};

template <bool kL1, typename T, typename Points, typename Point>
void RunBatchOf(std::span<const Point> query, std::span<const BatchCandidate<Point>> candidates,
                double* out, InstructionSet instruction_set) {
  thread_local Batch batch;
  Prepare<Points>(query, candidates, batch);
  double lanes[kLanes];
  RunBatchOn<kL1, T>(instruction_set, batch, lanes);
  std::copy(lanes, lanes + candidates.size(), out);
}

template <bool kL1, typename Points, typename Point>
void ScreenBatchOf(std::span<const Point> query, std::span<const BatchCandidate<Point>> candidates,
                   bool* kept, InstructionSet instruction_set) {
  double lanes[kLanes];
  RunBatchOf<kL1, float, Points>(query, candidates, lanes, instruction_set);
  for (std::size_t c = 0; c < candidates.size(); ++c) kept[c] = !std::isinf(lanes[c]);
}

}  // namespace

void BatchDtw(std::span<const FeaturePoint> query,
              std::span<const BatchCandidate<FeaturePoint>> candidates, double* out,
              InstructionSet instruction_set) {
  RunBatchOf<false, double, FeatureCoordinates>(query, candidates, out, instruction_set);
}

void BatchDtw(std::span<const Symbol> query, std::span<const BatchCandidate<Symbol>> candidates,
              double* out, InstructionSet instruction_set) {
  RunBatchOf<true, double, SymbolCoordinates>(query, candidates, out, instruction_set);
}

void ScreenBatch(std::span<const FeaturePoint> query,
                 std::span<const BatchCandidate<FeaturePoint>> candidates, bool* kept,
                 InstructionSet instruction_set) {
  ScreenBatchOf<false, FeatureCoordinates>(query, candidates, kept, instruction_set);
}

void ScreenBatch(std::span<const Symbol> query, std::span<const BatchCandidate<Symbol>> candidates,
                 bool* kept, InstructionSet instruction_set) {
  ScreenBatchOf<true, SymbolCoordinates>(query, candidates, kept, instruction_set);
}

}  // namespace motionq::search::internal
