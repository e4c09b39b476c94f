// SVG pictures of quantized clips, written as text with no plotting library:
// - a clip's symbol timeline (the paper's Figure 4) above its 8-bin histogram (Figure 6);
// - a search: the query's histogram beside each hit's, on one shared scale;
// - segment search matches: the matched clips' timelines with the matched ranges marked;
// - stick-figure poses, in the clip picture and in each search panel.
//
// Elements carry classes for tools and tests: every timeline run is a <rect class="run"
// data-symbol=...>, every histogram bar a <rect class="bar" data-symbol=...> (one per symbol,
// zero-height when the symbol is absent), each histogram panel a <g class="histogram">.
// Pure functions of their input; text is XML-escaped. Thread-safe.
#ifndef MOTIONQ_CLIENT_SVG_PLOT_H_
#define MOTIONQ_CLIENT_SVG_PLOT_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"
#include "client/symbol_names.h"

namespace motionq::client {

using HistogramBins = std::array<double, kSymbolCount>;

struct PlotRun {
  int symbol = 0;       // numeric motionq.v1.Symbol
  uint32_t length = 0;  // windows
};

// Stick figures of a clip at chosen moments (IngestService.GetPoses), drawn in the body parts'
// symbol colours (torso T, arms A, legs L): every bone is a <line class="bone" data-part=...>
// inside a <g class="pose" data-view="front|side" data-seconds=...>.
struct PoseStrip {
  struct Joint {
    int parent = -1;  // an earlier joint; -1 for the root
    int part = -1;    // 0 torso, 1 arms, 2 legs; -1 none
  };
  struct Pose {
    double seconds = 0;
    std::vector<std::array<double, 3>> positions;  // one per joint
  };
  std::vector<Joint> joints;
  int up_axis = 1;  // 0, 1, 2: x, y, z
  bool up_negative = false;
  std::vector<Pose> poses;

  bool empty() const { return joints.empty() || poses.empty(); }
};

// A marked time range of a clip (e.g. a segment search match).
struct TimeMark {
  double start_seconds = 0;
  double end_seconds = 0;
  std::string label;  // drawn above the range, e.g. "#1"
};

struct ClipPlot {
  std::string name;
  std::string label;
  double fps = 120;
  uint32_t frame_count = 0;
  std::vector<PlotRun> runs;
  HistogramBins histogram{};
  // The codebook's window length and stride in seconds; when either is 0 the windows are
  // spread evenly over the clip's duration.
  double window_seconds = 0;
  double stride_seconds = 0;
  // Drawn over the timeline as <g class="mark" data-start=... data-end=...>.
  std::vector<TimeMark> marks;
  // Drawn above the timeline, front and side view, when not empty.
  PoseStrip poses;
};

std::string RenderClipSvg(const ClipPlot& clip);

struct HistogramPanel {
  std::string title;     // e.g. "#1 07_01.amc"
  std::string subtitle;  // e.g. "walk  d=0.012"
  HistogramBins bins{};
  // Drawn under the bars (front view) when not empty.
  PoseStrip poses;
};

// One timeline per clip, stacked, with its marks (no histograms): where segment search matches
// lie.
std::string RenderTimelinesSvg(absl::string_view title, const std::vector<ClipPlot>& clips);

// The query's panel first, then one per hit; hit panels also mark the query's bins.
std::string RenderSearchSvg(const HistogramPanel& query, const std::vector<HistogramPanel>& hits);

// Escapes &, <, >, " and ' for XML text and attribute values.
std::string XmlEscape(absl::string_view text);

}  // namespace motionq::client

#endif  // MOTIONQ_CLIENT_SVG_PLOT_H_
