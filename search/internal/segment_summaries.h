// Compact per-clip summaries for the first, cheapest pass of exact DTW search: a lower bound of
// every stored clip's DTW distance to the query from a few hundred bytes per clip, without
// reading its features.
//
// A clip of m windows is cut into kSegments pieces of equal normalised time (window j belongs to
// segment floor(kSegments j / (m - 1))), each kept as the bounding box of its points (for
// symbols, the body-part values present). The bound is LB_Keogh's (dtw_bounds.h) at that
// resolution: the query's rows are grouped into kQuerySlices slices of normalised time, each
// with its own bounding box; a row of slice r can only be aligned with clip windows whose
// normalised time lies within band + 1/(n-1) + 2/(m-1) of the slice (the last two terms cover
// DtwBand' rounding and widening), all inside the union of the clip's segments that
// overlap that range. Every row therefore costs at least the distance between its slice's box
// and that union, and the sum over rows bounds the DTW cost. Clips are grouped by length, so
// that each group can use the ranges of its shortest clip, and stored in blocks of kLanes
// clips, coordinate-major, for vector code; the unions of segment ranges are each two of the
// prefix and suffix boxes of runs of segments, built per block (van Herk and Gil-Werman's
// sliding extrema).
//
// Beside the blocks lie each clip's profiles for the approximate search: the mean point of each
// of kProfileSlices slices of normalised time, of the features and of the symbols (each body
// part 1 where active, 0 where not). The distance between two profiles, the mean over slices
// of the distance between their points (Euclidean for features, L1 for symbols, as DTW's local
// costs), estimates the DTW distance without aligning anything: no bound, but a shortlist of
// the clips nearest by it holds most of the nearest by DTW (recall measured in
// bench/README.md).
//
// Not synchronised: the bounds may be computed concurrently; Add/Remove/Clear need exclusion.
// A bound pass may split its blocks over `threads` threads of a WorkerPool.
#ifndef MOTIONQ_SEARCH_INTERNAL_SEGMENT_SUMMARIES_H_
#define MOTIONQ_SEARCH_INTERNAL_SEGMENT_SUMMARIES_H_

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <unordered_map>
#include <vector>

#include "core/dtw.h"
#include "core/instruction_set.h"
#include "core/internal/cache_line_allocator.h"
#include "core/symbol.h"
#include "search/indexed_clip.h"
#include "util/parallel.h"

namespace motionq::search::internal {

struct ScreenedClip {
  // A lower bound of the normalised DTW distance, or a profile distance (not a bound).
  float bound = 0;
  std::int64_t id = 0;
  const IndexedClipInfo* clip = nullptr;  // the entry Add was given
};

// The order screened clips are visited in: by bound, ties by id.
inline bool ScreenedBefore(const ScreenedClip& a, const ScreenedClip& b) {
  return a.bound < b.bound || (a.bound == b.bound && a.id < b.id);
}

class SegmentSummaries {
 public:
  static constexpr int kSegments = 32;
  static constexpr int kQuerySlices = 64;
  static constexpr int kLanes = 16;  // clips per block
  // Group g holds clips of kGroupLength[g] windows or more (group 0: single windows).
  static constexpr int kGroups = 18;
  static constexpr int kProfileSlices = 8;
  // A profile's coordinates in fixed point, kProfileScale units per unit (the slice means of
  // z-scores and of 0/1 parts lose nothing a ranking would see), clamped to 16 bits.
  static constexpr float kProfileScale = 256;
  using Profile = std::array<std::array<std::int16_t, 3>, kProfileSlices>;

  // Summarises `clip`, replacing an entry with the same id, and keeps its address (not owned; it
  // must stay valid until the entry is removed or replaced) for the bounds to return. A clip
  // without features is not stored; its symbols may be empty (then its symbol bound is 0).
  void Add(const IndexedClipInfo& clip);
  bool Remove(std::int64_t id);
  void Clear();
  // Makes room for these clips, so that adding them moves no block.
  void Reserve(std::span<const IndexedClipInfo> clips);
  std::size_t size() const { return where_.size(); }

  // (bound, id, entry) of every stored clip, appended to `out` in no particular order, on up
  // to `threads` threads of `pool` (the caller's included). The feature bounds are the same on
  // every instruction set; one the CPU lacks falls back to the baseline.
  void FeatureBounds(std::span<const FeaturePoint> query, double band_fraction,
                     std::vector<ScreenedClip>& out, WorkerPool& pool, int threads,
                     InstructionSet instruction_set = FastestInstructionSet()) const;
  void SymbolBounds(std::span<const Symbol> query, double band_fraction,
                    std::vector<ScreenedClip>& out, WorkerPool& pool, int threads) const;

  // The `count` stored clips nearest the query by profile distance among those `admit` accepts,
  // as (profile distance, id, entry) sorted by (distance, id), written to `out`, on up to
  // `threads` threads of `pool`. `admit` is asked only of clips that would enter a thread's
  // shortlist, from those threads at once. A clip stored without symbols has a symbol profile
  // of zeros.
  void NearestByFeatureProfile(std::span<const FeaturePoint> query, std::size_t count,
                               const std::function<bool(const ScreenedClip&)>& admit,
                               WorkerPool& pool, int threads, std::vector<ScreenedClip>& out) const;
  void NearestBySymbolProfile(std::span<const Symbol> query, std::size_t count,
                              const std::function<bool(const ScreenedClip&)>& admit,
                              WorkerPool& pool, int threads, std::vector<ScreenedClip>& out) const;

 private:
  // One block of kLanes clips. Empty segments and padding lanes hold empty boxes (lo > hi),
  // which a union ignores, and no symbol bits.
  struct Block {
    float lo[kSegments][3][kLanes];
    float hi[kSegments][3][kLanes];
    float count[kSegments][kLanes];  // windows in the segment
    // Bit 2d (2d + 1) of symbols[s]: body part d is inactive (active) somewhere in segment s.
    std::uint8_t symbols[kSegments][kLanes];
    float length[kLanes];  // windows in the clip
  };
  // The profiles of a block's clips, apart from the block so that a shortlist pass streams them.
  struct ProfileBlock {
    std::int16_t mean[kProfileSlices][3][kLanes];
  };
  using ProfileBlocks =
      std::vector<ProfileBlock, motionq::internal::CacheLineAllocator<ProfileBlock>>;
  struct Group {
    std::vector<Block, motionq::internal::CacheLineAllocator<Block>> blocks;
    ProfileBlocks feature_profiles, symbol_profiles;
    // The clips in lane order; their ids beside them, so that the bound passes (and the search's
    // sort by bound and id) read no entry.
    std::vector<std::int64_t> ids;
    std::vector<const IndexedClipInfo*> clips;
  };
  struct Slot {
    int group = 0;
    std::size_t lane = 0;  // block lane / kLanes, lane % kLanes
  };

  static int GroupOf(int length);
  // Calls each_block(part, group, block) for every block, on up to `threads` threads of `pool`;
  // `part` (below `threads`) names the thread.
  template <typename EachBlock>
  void VisitEveryBlock(WorkerPool& pool, int threads, const EachBlock& each_block) const;
  // Appends every stored clip to `out` with the bound block_bounds(part, group, block, bounds)
  // writes for the lanes of its block; `part` (below `threads`) names the thread's scratch.
  template <typename BlockBounds>
  void BoundEveryBlock(std::vector<ScreenedClip>& out, WorkerPool& pool, int threads,
                       const BlockBounds& block_bounds) const;
  // NearestBy*Profile over one of the blocks' profiles.
  template <bool kEuclidean>
  void NearestByProfile(const Profile& query, ProfileBlocks Group::*profiles, std::size_t count,
                        const std::function<bool(const ScreenedClip&)>& admit, WorkerPool& pool,
                        int threads, std::vector<ScreenedClip>& out) const;
  static void ClearLane(Group& group, std::size_t lane);
  void WriteLane(Group& group, std::size_t lane, std::span<const FeaturePoint> features,
                 std::span<const Symbol> symbols);
  void CopyLane(Group& group, std::size_t from, std::size_t to);

  std::array<Group, kGroups> groups_;
  std::unordered_map<std::int64_t, Slot> where_;
};

}  // namespace motionq::search::internal

#endif  // MOTIONQ_SEARCH_INTERNAL_SEGMENT_SUMMARIES_H_
