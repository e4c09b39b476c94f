#include "search/internal/batch_dtw.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "core/internal/semantic_cube.h"

namespace motionq::search::internal {
namespace {

constexpr int kLanes = kBatchLanes;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// One batch laid out lane-minor ([row or column][lane]) for the kernel.
struct Batch {
  int n = 0;                              // query rows
  int columns = 0;                        // the longest candidate's windows
  bool l1 = false;                        // local cost: L1 (symbols) or Euclidean (features) norm
  std::vector<float> query;               // [n][3]
  std::vector<float> points;              // [columns][3][kLanes]
  std::vector<std::int32_t> lo, hi;       // [n][kLanes]; an empty window (lo > hi) when unused
  std::vector<int> union_lo, union_hi;    // [n]: the columns some lane visits
  std::vector<double> abandon;            // [kLanes]
  std::vector<std::int32_t> length;       // [kLanes]
  std::vector<double> previous, current;  // [columns + 1][kLanes], column j at j + 1
};

// Eight lanes of doubles (GCC vector extension): one AVX-512 register, two AVX2 or four SSE2
// ones. Comparisons give lane masks; `mask ? a : b` selects lane-wise.
typedef double Doubles __attribute__((vector_size(8 * sizeof(double))));
constexpr int kHalf = 8;
static_assert(kLanes == 2 * kHalf);

[[gnu::always_inline]] inline Doubles Load(const double* at) {
  Doubles x;
  std::memcpy(&x, at, sizeof x);
  return x;
}
[[gnu::always_inline]] inline void Store(double* at, Doubles x) { std::memcpy(at, &x, sizeof x); }
[[gnu::always_inline]] inline Doubles Min(Doubles a, Doubles b) { return b < a ? b : a; }

// The local costs of cells (i, j) of every lane, in single precision as core/dtw.cc computes
// them, widened to double; +infinity outside a lane's window, so that such cells are +infinity
// without a select in the recurrence (infinity plus anything here is infinity). Always inlined,
// so that it is compiled for the instruction set of the kernel that calls it.
[[gnu::always_inline]] inline void Costs(const Batch& batch, int i, int j, double* cost) {
  const float* q = batch.query.data() + 3 * i;
  const float q0 = q[0], q1 = q[1], q2 = q[2];
  const float* x = batch.points.data() + static_cast<std::size_t>(j) * 3 * kLanes;
  const std::int32_t* lo = batch.lo.data() + static_cast<std::size_t>(i) * kLanes;
  const std::int32_t* hi = batch.hi.data() + static_cast<std::size_t>(i) * kLanes;
  float single[kLanes];
  if (batch.l1) {
    for (int l = 0; l < kLanes; ++l) {
      single[l] =
          std::abs(q0 - x[l]) + std::abs(q1 - x[kLanes + l]) + std::abs(q2 - x[2 * kLanes + l]);
    }
  } else {
    for (int l = 0; l < kLanes; ++l) {
      const float d0 = q0 - x[l], d1 = q1 - x[kLanes + l], d2 = q2 - x[2 * kLanes + l];
      single[l] = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
    }
  }
  for (int l = 0; l < kLanes; ++l) {
    const std::int32_t outside = (j - lo[l]) | (hi[l] - j);  // negative outside [lo, hi]
    single[l] = outside < 0 ? std::numeric_limits<float>::infinity() : single[l];
  }
  for (int l = 0; l < kLanes; ++l) cost[l] = single[l];
}

[[gnu::target_clones("avx512f", "avx2", "default")]] void RunBatch(Batch& batch, double* out) {
  const int n = batch.n;
  double* previous = batch.previous.data();
  double* current = batch.current.data();
  const Doubles infinity = Doubles{} + kInfinity;
  bool alive[kLanes];
  int alive_count = 0;
  for (int l = 0; l < kLanes; ++l) alive_count += (alive[l] = batch.length[l] > 0);

  // Row 0: each lane's path runs along it up to its window's end.
  {
    Doubles sum[2] = {};
    alignas(64) double cost[kLanes];
    for (int j = 0; j <= batch.union_hi[0]; ++j) {
      Costs(batch, 0, j, cost);
      double* cell = previous + static_cast<std::size_t>(j + 1) * kLanes;
      sum[0] += Load(cost);
      sum[1] += Load(cost + kHalf);
      Store(cell, sum[0]);
      Store(cell + kHalf, sum[1]);
    }
    for (int l = 0; l < kLanes; ++l) {
      if (alive[l] && previous[kLanes + l] > batch.abandon[l]) {
        alive[l] = false;
        --alive_count;
      }
    }
  }
  for (int i = 1; i < n && alive_count > 0; ++i) {
    const int first = batch.union_lo[i], last = batch.union_hi[i];
    // The rows' ranges never move left, so of the cells an older row left in `current`, the next
    // row reads only the one left of this row's range (as its diagonal); cells right of it were
    // never written.
    if (first > 0) {
      double* stale = current + static_cast<std::size_t>(first) * kLanes;
      Store(stale, infinity);
      Store(stale + kHalf, infinity);
    }
    // Two halves of eight lanes, two independent chains.
    Doubles left0 = infinity, left1 = infinity, row_min0 = infinity, row_min1 = infinity;
    alignas(64) double cost[kLanes];
    for (int j = first; j <= last; ++j) {
      Costs(batch, i, j, cost);
      const double* up = previous + static_cast<std::size_t>(j + 1) * kLanes;
      const double* diagonal = previous + static_cast<std::size_t>(j) * kLanes;
      double* cell = current + static_cast<std::size_t>(j + 1) * kLanes;
      left0 = Min(Min(Load(up), Load(diagonal)), left0) + Load(cost);
      left1 = Min(Min(Load(up + kHalf), Load(diagonal + kHalf)), left1) + Load(cost + kHalf);
      Store(cell, left0);
      Store(cell + kHalf, left1);
      row_min0 = Min(row_min0, left0);
      row_min1 = Min(row_min1, left1);
    }
    const Doubles row_min[2] = {row_min0, row_min1};
    alignas(64) double minimum[kLanes];
    Store(minimum, row_min[0]);
    Store(minimum + kHalf, row_min[1]);
    for (int l = 0; l < kLanes; ++l) {
      if (alive[l] && minimum[l] > batch.abandon[l]) {
        alive[l] = false;
        --alive_count;
      }
    }
    std::swap(previous, current);
  }
  for (int l = 0; l < kLanes; ++l) {
    const int m = batch.length[l];
    if (m == 0) continue;
    const double total = previous[static_cast<std::size_t>(m) * kLanes + l];
    out[l] = !alive[l] || total > batch.abandon[l] ? kInfinity : total / (n + m);
  }
}

template <typename Points, typename Point>
void Prepare(std::span<const Point> query, std::span<const BatchCandidate<Point>> candidates,
             bool l1, Batch& batch) {
  const int n = static_cast<int>(query.size());
  int columns = 0;
  for (const auto& candidate : candidates) {
    columns = std::max(columns, static_cast<int>(candidate.points.size()));
  }
  batch.n = n;
  batch.columns = columns;
  batch.l1 = l1;
  batch.query.resize(3 * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) batch.query[3 * i + d] = Points::Coordinate(query[i], d);
  }
  batch.points.assign(static_cast<std::size_t>(columns) * 3 * kLanes, 0.0f);
  batch.lo.assign(static_cast<std::size_t>(n) * kLanes, 1);
  batch.hi.assign(static_cast<std::size_t>(n) * kLanes, 0);
  batch.abandon.assign(kLanes, -1.0);
  batch.length.assign(kLanes, 0);
  batch.union_lo.assign(n, columns);
  batch.union_hi.assign(n, -1);
  for (std::size_t l = 0; l < candidates.size(); ++l) {
    const BatchCandidate<Point>& candidate = candidates[l];
    const int m = static_cast<int>(candidate.points.size());
    batch.length[l] = m;
    batch.abandon[l] = candidate.abandon_above;
    for (int j = 0; j < m; ++j) {
      for (int d = 0; d < 3; ++d) {
        batch.points[(static_cast<std::size_t>(j) * 3 + d) * kLanes + l] =
            Points::Coordinate(candidate.points[j], d);
      }
    }
    for (int i = 0; i < n; ++i) {
      const int lo = candidate.windows->lo[i], hi = candidate.windows->hi[i];
      batch.lo[static_cast<std::size_t>(i) * kLanes + l] = lo;
      batch.hi[static_cast<std::size_t>(i) * kLanes + l] = hi;
      batch.union_lo[i] = std::min(batch.union_lo[i], lo);
      batch.union_hi[i] = std::max(batch.union_hi[i], hi);
    }
  }
  batch.previous.assign(static_cast<std::size_t>(columns + 1) * kLanes, kInfinity);
  batch.current.assign(batch.previous.size(), kInfinity);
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
              std::span<const BatchCandidate<FeaturePoint>> candidates, double* out) {
  thread_local Batch batch;
  Prepare<FeatureCoordinates>(query, candidates, /*l1=*/false, batch);
  double lanes[kLanes];
  RunBatch(batch, lanes);
  std::copy(lanes, lanes + candidates.size(), out);
}

void BatchDtw(std::span<const Symbol> query, std::span<const BatchCandidate<Symbol>> candidates,
              double* out) {
  thread_local Batch batch;
  Prepare<SymbolCoordinates>(query, candidates, /*l1=*/true, batch);
  double lanes[kLanes];
  RunBatch(batch, lanes);
  std::copy(lanes, lanes + candidates.size(), out);
}

}  // namespace motionq::search::internal
