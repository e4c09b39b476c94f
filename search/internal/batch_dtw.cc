#include "search/internal/batch_dtw.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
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
  const BandWindows* windows[kLanes] = {};      // null for an unused lane
  double abandon[kLanes] = {};
  std::int32_t length[kLanes] = {};       // 0 for an unused lane
  std::vector<double> previous, current;  // [columns + 1][kLanes], column j at j + 1
};

// The local costs of row i's cells in column j for every lane, in single precision as
// core/dtw.cc computes them (L1 norm for symbols, Euclidean for features), widened to double;
// +infinity outside a lane's window, so that such cells are +infinity without a select in the
// recurrence (infinity plus anything here is infinity). Always inlined, so that it is compiled
// for the instruction set of the kernel that calls it.
template <bool kL1>
struct RowCosts {
  float q0, q1, q2;  // the query's row
  const float* points;
  const std::int32_t *lo, *hi;

  [[gnu::always_inline]] inline void At(int j, double* cost) const {
    const float* x = points + static_cast<std::size_t>(j) * 3 * kLanes;
    float single[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      const float d0 = q0 - x[l], d1 = q1 - x[kLanes + l], d2 = q2 - x[2 * kLanes + l];
      single[l] =
          kL1 ? std::abs(d0) + std::abs(d1) + std::abs(d2) : std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
    }
    for (int l = 0; l < kLanes; ++l) {
      const std::int32_t outside = (j - lo[l]) | (hi[l] - j);  // negative outside [lo, hi]
      single[l] = outside < 0 ? std::numeric_limits<float>::infinity() : single[l];
    }
    for (int l = 0; l < kLanes; ++l) cost[l] = single[l];
  }
};

// One row's cells of every lane, in vector registers of kBytes.
template <bool kL1, int kBytes>
[[gnu::always_inline]] inline void RunBatch(Batch& batch, double* out) {
  using Cells = Lanes<double, kLanes, kBytes>;
  const int n = batch.n;
  double* previous = batch.previous.data();
  double* current = batch.current.data();
  const Cells infinity = Cells::All(kInfinity);
  const auto cell = [](double* row, int j) {
    return row + static_cast<std::size_t>(j + 1) * kLanes;
  };
  const auto mark_outside = [&](double* row, int j) { infinity.Store(cell(row, j)); };
  bool alive[kLanes];
  int alive_count = 0;
  for (int l = 0; l < kLanes; ++l) alive_count += (alive[l] = batch.length[l] > 0);
  // Row i's windows; a lane out of the race has an empty one. Of the columns they span, `first`
  // to `last`, `first` only moves right as i grows; `last` falls back when lanes drop out.
  alignas(64) std::int32_t lo[kLanes], hi[kLanes];
  int first = 0, last = -1;
  const auto windows_of_row = [&](int i) {
    first = batch.columns;
    last = -1;
    for (int l = 0; l < kLanes; ++l) {
      lo[l] = alive[l] ? batch.windows[l]->lo[i] : 1;
      hi[l] = alive[l] ? batch.windows[l]->hi[i] : 0;
      if (alive[l]) {
        first = std::min(first, lo[l]);
        last = std::max(last, hi[l]);
      }
    }
    if (last >= batch.ready) {
      const int to = std::min(batch.columns, std::max(last + 1, batch.ready + 2 * kLanes));
      batch.transpose(batch, batch.ready, to);
      batch.ready = to;
    }
  };
  const auto costs_of_row = [&](int i) {
    const float* q = batch.query.data() + 3 * static_cast<std::size_t>(i);
    return RowCosts<kL1>{q[0], q[1], q[2], batch.points.data(), lo, hi};
  };
  const auto abandon_lanes_above = [&](const double* minimum) {
    for (int l = 0; l < kLanes; ++l) {
      if (alive[l] && minimum[l] > batch.abandon[l]) {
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
    const RowCosts<kL1> costs = costs_of_row(0);
    Cells sum = Cells::All(0);
    alignas(64) double cost[kLanes];
    for (int j = 0; j <= last; ++j) {
      costs.At(j, cost);
      sum = sum + Cells::Load(cost);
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
    const RowCosts<kL1> costs = costs_of_row(i);
    alignas(64) double cost[kLanes];
    for (int j = first; j <= last; ++j) {
      costs.At(j, cost);
      left = Min(Min(Cells::Load(cell(previous, j)), Cells::Load(cell(previous, j - 1))), left) +
             Cells::Load(cost);
      left.Store(cell(current, j));
      row_min = Min(row_min, left);
    }
    alignas(64) double minimum[kLanes];
    row_min.Store(minimum);
    abandon_lanes_above(minimum);
    computed_last = last;
    std::swap(previous, current);
  }
  for (int l = 0; l < kLanes; ++l) {
    const int m = batch.length[l];
    if (m == 0) continue;
    const double total = alive[l] ? cell(previous, m - 1)[l] : kInfinity;
    out[l] = total > batch.abandon[l] ? kInfinity : total / (n + m);
  }
}

// The kernel compiled for each instruction set, with its register width.
template <bool kL1>
[[gnu::target("avx512f")]] void RunBatchAvx512(Batch& batch, double* out) {
  RunBatch<kL1, RegisterBytes(InstructionSet::kAvx512)>(batch, out);
}
template <bool kL1>
[[gnu::target("avx2")]] void RunBatchAvx2(Batch& batch, double* out) {
  RunBatch<kL1, RegisterBytes(InstructionSet::kAvx2)>(batch, out);
}
template <bool kL1>
void RunBatchBaseline(Batch& batch, double* out) {
  RunBatch<kL1, RegisterBytes(InstructionSet::kBaseline)>(batch, out);
}

template <bool kL1>
void RunBatchOn(InstructionSet instruction_set, Batch& batch, double* out) {
  using Kernel = void (*)(Batch&, double*);
  KernelFor<Kernel>(instruction_set, RunBatchBaseline<kL1>, RunBatchAvx2<kL1>, RunBatchAvx512<kL1>)(
      batch, out);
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
    batch.windows[l] = used ? candidates[l].windows : nullptr;
    batch.abandon[l] = used ? candidates[l].abandon_above : -1.0;
    batch.length[l] = used ? static_cast<std::int32_t>(candidates[l].points.size()) : 0;
  }
  // Cells are written before they are read (RunBatch marks the ones outside a row).
  batch.previous.resize(static_cast<std::size_t>(columns + 1) * kLanes);
  batch.current.resize(batch.previous.size());
}

struct FeatureCoordinates {
  static float Coordinate(const FeaturePoint& p, int d) { return p[d]; }
};
struct SymbolCoordinates {
  static float Coordinate(Symbol s, int d) {
    return motionq::internal::kSymbolActiveParts[static_cast<int>(s)][d] ? 1.0f : 0.0f;
  }
};

}  // namespace

void BatchDtw(std::span<const FeaturePoint> query,
              std::span<const BatchCandidate<FeaturePoint>> candidates, double* out,
              InstructionSet instruction_set) {
  thread_local Batch batch;
  Prepare<FeatureCoordinates>(query, candidates, batch);
  double lanes[kLanes];
  RunBatchOn<false>(instruction_set, batch, lanes);
  std::copy(lanes, lanes + candidates.size(), out);
}

void BatchDtw(std::span<const Symbol> query, std::span<const BatchCandidate<Symbol>> candidates,
              double* out, InstructionSet instruction_set) {
  thread_local Batch batch;
  Prepare<SymbolCoordinates>(query, candidates, batch);
  double lanes[kLanes];
  RunBatchOn<true>(instruction_set, batch, lanes);
  std::copy(lanes, lanes + candidates.size(), out);
}

}  // namespace motionq::search::internal
