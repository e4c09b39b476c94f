#include "client/svg_plot.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/string_view.h"

namespace motionq::client {
namespace {

// One colour per symbol, in kSymbolNames order; "null" is a neutral grey.
constexpr std::array<absl::string_view, kSymbolCount> kSymbolColours = {
    "#bdbdbd", "#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#17becf", "#e6ab02", "#d62728"};

constexpr absl::string_view kStyle =
    "<style>text{font-family:DejaVu Sans,Arial,Helvetica,sans-serif;fill:#222}"
    ".title{font-size:20px;font-weight:bold}.subtitle{font-size:13px;fill:#555}"
    ".heading{font-size:14px;font-weight:bold}.tick{font-size:11px;fill:#555}"
    ".axis{stroke:#444;stroke-width:1}.grid{stroke:#e4e4e4;stroke-width:1}"
    ".value{font-size:11px}.legend-label{font-size:12px}"
    ".panel-title{font-size:12px;font-weight:bold}.panel-subtitle{font-size:11px;fill:#555}"
    ".query-marker{stroke:#000;stroke-width:2}</style>\n";

std::string Num(double value) { return absl::StrFormat("%.2f", value); }

void OpenSvg(std::string& svg, double width, double height, absl::string_view title) {
  absl::StrAppend(&svg, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n",
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"", Num(width), "\" height=\"",
                  Num(height), "\" viewBox=\"0 0 ", Num(width), " ", Num(height), "\">\n<title>",
                  XmlEscape(title), "</title>\n", kStyle,
                  "<rect class=\"background\" x=\"0\" y=\"0\" width=\"", Num(width), "\" height=\"",
                  Num(height), "\" fill=\"#ffffff\"/>\n");
}

void Text(std::string& svg, double x, double y, absl::string_view css_class, absl::string_view text,
          absl::string_view anchor = "start") {
  absl::StrAppend(&svg, "<text class=\"", css_class, "\" x=\"", Num(x), "\" y=\"", Num(y),
                  "\" text-anchor=\"", anchor, "\">", XmlEscape(text), "</text>\n");
}

void Line(std::string& svg, double x1, double y1, double x2, double y2,
          absl::string_view css_class) {
  absl::StrAppend(&svg, "<line class=\"", css_class, "\" x1=\"", Num(x1), "\" y1=\"", Num(y1),
                  "\" x2=\"", Num(x2), "\" y2=\"", Num(y2), "\"/>\n");
}

// A step of 1, 2 or 5 times a power of ten giving about `target` intervals over `span`.
double NiceStep(double span, int target) {
  if (!(span > 0)) return 1;
  const double raw = span / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double factor : {1.0, 2.0, 5.0}) {
    if (raw <= factor * magnitude) return factor * magnitude;
  }
  return 10 * magnitude;
}

// The histogram scale's top: the largest bin rounded up to a tenth, at least 0.1.
double HistogramTop(double largest) {
  return std::clamp(std::ceil(largest * 10 - 1e-9) / 10, 0.1, 1.0);
}

std::string Percent(double fraction) { return absl::StrFormat("%.1f%%", 100 * fraction); }

// Eight bars in the box (x, y, width, height) scaled so that `top` fills the height.
// `marker` (the query's bins) draws a horizontal tick per bin when given.
void Bars(std::string& svg, double x, double y, double width, double height, double top,
          const HistogramBins& bins, const HistogramBins* marker, bool value_labels,
          double name_font_px) {
  const double slot = width / kSymbolCount;
  const double bar_width = slot * 0.66;
  for (int s = 0; s < kSymbolCount; ++s) {
    const double fraction = std::clamp(bins[s], 0.0, 1.0);
    const double bar_height = height * std::min(fraction / top, 1.0);
    const double bar_x = x + s * slot + (slot - bar_width) / 2;
    const std::string name(SymbolName(s));
    absl::StrAppend(&svg, "<rect class=\"bar\" data-symbol=\"", name, "\" data-fraction=\"",
                    absl::StrFormat("%.6f", fraction), "\" x=\"", Num(bar_x), "\" y=\"",
                    Num(y + height - bar_height), "\" width=\"", Num(bar_width), "\" height=\"",
                    Num(bar_height), "\" fill=\"", kSymbolColours[s], "\"><title>", name, ": ",
                    Percent(fraction), "</title></rect>\n");
    if (value_labels) {
      Text(svg, bar_x + bar_width / 2, y + height - bar_height - 5, "value", Percent(fraction),
           "middle");
    }
    if (marker != nullptr) {
      const double marker_y = y + height - height * std::min((*marker)[s] / top, 1.0);
      Line(svg, bar_x - 3, marker_y, bar_x + bar_width + 3, marker_y, "query-marker");
    }
    absl::StrAppend(&svg, "<text class=\"tick\" x=\"", Num(bar_x + bar_width / 2), "\" y=\"",
                    Num(y + height + name_font_px + 3), "\" text-anchor=\"middle\" style=\"",
                    "font-size:", Num(name_font_px), "px\">", name, "</text>\n");
  }
  Line(svg, x, y + height, x + width, y + height, "axis");
}

void Legend(std::string& svg, double x, double y, double item_width) {
  absl::StrAppend(&svg, "<g class=\"legend\">\n");
  for (int s = 0; s < kSymbolCount; ++s) {
    const double item_x = x + s * item_width;
    absl::StrAppend(&svg, "<g class=\"legend-item\" data-symbol=\"", SymbolName(s), "\"><rect x=\"",
                    Num(item_x), "\" y=\"", Num(y - 11), "\" width=\"14\" ",
                    "height=\"14\" fill=\"", kSymbolColours[s], "\"/>");
    Text(svg, item_x + 20, y, "legend-label", SymbolName(s));
    absl::StrAppend(&svg, "</g>\n");
  }
  absl::StrAppend(&svg, "</g>\n");
}

// The horizontal axis of a view: front shows the lowest-numbered axis that is not up (x for a
// y-up rig), side the other one.
int HorizontalAxis(const PoseStrip& strip, bool side) {
  const int first = strip.up_axis == 0 ? 1 : 0;
  const int second = 3 - strip.up_axis - first;
  return side ? second : first;
}

// Length units to pixels, the same for every pose of the strip and both views, so that the
// tallest pose fills `height` and the widest fits a cell.
double PoseScale(const PoseStrip& strip, double cell_width, double height) {
  double up_min = INFINITY, up_max = -INFINITY, widest = 0;
  for (const PoseStrip::Pose& pose : strip.poses) {
    for (const bool side : {false, true}) {
      const int h = HorizontalAxis(strip, side);
      double h_min = INFINITY, h_max = -INFINITY;
      for (const auto& p : pose.positions) {
        up_min = std::min(up_min, p[strip.up_axis]);
        up_max = std::max(up_max, p[strip.up_axis]);
        h_min = std::min(h_min, p[h]);
        h_max = std::max(h_max, p[h]);
      }
      if (h_max > h_min) widest = std::max(widest, h_max - h_min);
    }
  }
  const double tallest = up_max > up_min ? up_max - up_min : 1;
  return std::min(0.9 * height / tallest, widest > 0 ? 0.9 * cell_width / widest : INFINITY);
}

// One row of stick figures in the box, one cell per pose, each centred in its cell, all
// standing on the lowest point of the strip; times under the front view.
void PoseRow(std::string& svg, const PoseStrip& strip, bool side, double left, double top,
             double width, double height, bool time_labels) {
  constexpr absl::string_view kPartNames[] = {"torso", "arms", "legs"};
  const double cell = width / strip.poses.size();
  const double scale = PoseScale(strip, cell, height);
  const double up_sign = strip.up_negative ? -1 : 1;
  double floor = INFINITY;
  for (const PoseStrip::Pose& pose : strip.poses) {
    for (const auto& p : pose.positions) floor = std::min(floor, up_sign * p[strip.up_axis]);
  }
  const int h = HorizontalAxis(strip, side);
  for (std::size_t i = 0; i < strip.poses.size(); ++i) {
    const PoseStrip::Pose& pose = strip.poses[i];
    double h_min = INFINITY, h_max = -INFINITY;
    for (const auto& p : pose.positions) {
      h_min = std::min(h_min, p[h]);
      h_max = std::max(h_max, p[h]);
    }
    const double centre_x = left + (i + 0.5) * cell, centre_h = (h_min + h_max) / 2;
    const auto x = [&](const std::array<double, 3>& p) {
      return centre_x + scale * (p[h] - centre_h);
    };
    const auto y = [&](const std::array<double, 3>& p) {
      return top + height - 0.05 * height - scale * (up_sign * p[strip.up_axis] - floor);
    };
    absl::StrAppend(&svg, "<g class=\"pose\" data-view=\"", side ? "side" : "front",
                    "\" data-seconds=\"", absl::StrFormat("%.3f", pose.seconds), "\">\n");
    for (std::size_t j = 0; j < strip.joints.size() && j < pose.positions.size(); ++j) {
      const PoseStrip::Joint& joint = strip.joints[j];
      if (joint.parent < 0 || static_cast<std::size_t>(joint.parent) >= pose.positions.size()) {
        continue;
      }
      const bool placed = joint.part >= 0 && joint.part < 3;
      const auto& from = pose.positions[joint.parent];
      const auto& to = pose.positions[j];
      absl::StrAppend(&svg, "<line class=\"bone\" data-part=\"",
                      placed ? kPartNames[joint.part] : "none", "\" x1=\"", Num(x(from)),
                      "\" y1=\"", Num(y(from)), "\" x2=\"", Num(x(to)), "\" y2=\"", Num(y(to)),
                      "\" stroke=\"", placed ? kSymbolColours[1 + joint.part] : "#888888",
                      "\" stroke-width=\"2\" stroke-linecap=\"round\"/>\n");
    }
    absl::StrAppend(&svg, "</g>\n");
    if (time_labels) {
      Text(svg, centre_x, top + height + 12, "tick", absl::StrFormat("%.2f s", pose.seconds),
           "middle");
    }
  }
}

}  // namespace

std::string XmlEscape(absl::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out.append("&amp;");
        break;
      case '<':
        out.append("&lt;");
        break;
      case '>':
        out.append("&gt;");
        break;
      case '"':
        out.append("&quot;");
        break;
      case '\'':
        out.append("&apos;");
        break;
      default:
        // Control characters other than tab and newline are not allowed in XML 1.0.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') {
          out.push_back(' ');
        } else {
          out.push_back(c);
        }
    }
  }
  return out;
}

// The clip's symbol timeline in the box (left, top, width, height), its marks over it, and a
// time axis below it; returns the axis' y.
static double Timeline(std::string& svg, const ClipPlot& clip, double left, double top,
                       double width, double height) {
  const double fps = clip.fps > 0 ? clip.fps : 120;
  const double duration = clip.frame_count / fps;
  uint64_t window_count = 0;
  for (const PlotRun& run : clip.runs) window_count += run.length;
  double stride = clip.stride_seconds, window = clip.window_seconds;
  if (!(stride > 0 && window > 0)) {
    stride = window_count > 0 ? duration / window_count : 0;
    window = stride;
  }
  // Window i is drawn over its stride-wide slot centred on the window's centre.
  const double first_start = (window - stride) / 2;
  const double axis_end = std::max({duration, first_start + window_count * stride, 1e-9});
  const auto time_x = [&](double t) { return left + width * t / axis_end; };

  absl::StrAppend(&svg, "<rect class=\"timeline-frame\" x=\"", Num(left), "\" y=\"", Num(top),
                  "\" width=\"", Num(width), "\" height=\"", Num(height),
                  "\" fill=\"#f4f4f4\" stroke=\"#999\"/>\n", "<g class=\"timeline\">\n");
  uint64_t start_window = 0;
  for (const PlotRun& run : clip.runs) {
    const double t0 = first_start + start_window * stride;
    const double t1 = first_start + (start_window + run.length) * stride;
    const std::string name(SymbolName(run.symbol));
    const absl::string_view colour =
        run.symbol >= 0 && run.symbol < kSymbolCount ? kSymbolColours[run.symbol] : "#000000";
    absl::StrAppend(&svg, "<rect class=\"run\" data-symbol=\"", name, "\" data-start-window=\"",
                    start_window, "\" data-windows=\"", run.length, "\" x=\"", Num(time_x(t0)),
                    "\" y=\"", Num(top), "\" width=\"", Num(time_x(t1) - time_x(t0)),
                    "\" height=\"", Num(height), "\" fill=\"", colour, "\"><title>",
                    absl::StrFormat("%s: %.2f-%.2f s (%d windows)", name, t0, t1, run.length),
                    "</title></rect>\n");
    start_window += run.length;
  }
  absl::StrAppend(&svg, "</g>\n");
  for (const TimeMark& mark : clip.marks) {
    const double x0 = time_x(mark.start_seconds), x1 = time_x(mark.end_seconds);
    absl::StrAppend(&svg, "<g class=\"mark\" data-start=\"",
                    absl::StrFormat("%.3f", mark.start_seconds), "\" data-end=\"",
                    absl::StrFormat("%.3f", mark.end_seconds), "\"><rect x=\"", Num(x0), "\" y=\"",
                    Num(top - 4), "\" width=\"", Num(x1 - x0), "\" height=\"", Num(height + 8),
                    "\" fill=\"none\" stroke=\"#000\" stroke-width=\"2\"/>");
    Text(svg, (x0 + x1) / 2, top - 8, "tick", mark.label, "middle");
    absl::StrAppend(&svg, "</g>\n");
  }
  const double axis_y = top + height;
  Line(svg, left, axis_y, left + width, axis_y, "axis");
  const double step = NiceStep(axis_end, 10);
  for (double t = 0; t <= axis_end + 1e-9; t += step) {
    Line(svg, time_x(t), axis_y, time_x(t), axis_y + 5, "axis");
    Text(svg, time_x(t), axis_y + 18, "tick", absl::StrFormat("%g", std::round(t * 100) / 100),
         "middle");
  }
  Text(svg, left + width / 2, axis_y + 36, "tick", "time (s)", "middle");
  return axis_y;
}

std::string RenderClipSvg(const ClipPlot& clip) {
  constexpr double kWidth = 960, kLeft = 70, kRight = 30;
  constexpr double kPlotWidth = kWidth - kLeft - kRight;
  constexpr double kPoseHeight = 120, kPoseGap = 16;
  // The poses, when drawn, push everything below them down.
  const double shift = clip.poses.empty() ? 0 : 2 * kPoseHeight + kPoseGap + 48;
  constexpr double kTimelineHeight = 56, kHistogramHeight = 200;
  const double height = 560 + shift;
  const double timeline_top = 104 + shift, histogram_top = 300 + shift;

  const double fps = clip.fps > 0 ? clip.fps : 120;
  const double duration = clip.frame_count / fps;
  uint64_t window_count = 0;
  for (const PlotRun& run : clip.runs) window_count += run.length;

  std::string svg;
  const std::string title =
      clip.label.empty() ? clip.name : absl::StrCat(clip.name, " (", clip.label, ")");
  OpenSvg(svg, kWidth, height, title);
  Text(svg, kLeft, 34, "title", clip.name);
  std::string subtitle = clip.label.empty() ? "no label" : absl::StrCat("label: ", clip.label);
  absl::StrAppendFormat(&subtitle, "   |   %d frames at %g fps = %.2f s   |   %d windows",
                        clip.frame_count, fps, duration, window_count);
  Text(svg, kLeft, 58, "subtitle", subtitle);

  if (!clip.poses.empty()) {
    Text(svg, kLeft, 92, "heading", "Poses: front view above, side view below");
    absl::StrAppend(&svg, "<g class=\"poses\">\n");
    PoseRow(svg, clip.poses, /*side=*/false, kLeft, 100, kPlotWidth, kPoseHeight,
            /*time_labels=*/false);
    PoseRow(svg, clip.poses, /*side=*/true, kLeft, 100 + kPoseHeight + kPoseGap, kPlotWidth,
            kPoseHeight, /*time_labels=*/true);
    absl::StrAppend(&svg, "</g>\n");
  }
  Text(svg, kLeft, 92 + shift, "heading", "Symbol timeline");
  const double axis_y = Timeline(svg, clip, kLeft, timeline_top, kPlotWidth, kTimelineHeight);
  Legend(svg, kLeft, axis_y + 64, kPlotWidth / kSymbolCount);

  Text(svg, kLeft, histogram_top - 24, "heading", "Symbol histogram");
  const double top = HistogramTop(*std::max_element(clip.histogram.begin(), clip.histogram.end()));
  const double tick_step = top <= 0.3 ? 0.05 : 0.1;
  for (double v = 0; v <= top + 1e-9; v += tick_step) {
    const double y = histogram_top + kHistogramHeight * (1 - v / top);
    Line(svg, kLeft, y, kLeft + kPlotWidth, y, "grid");
    Text(svg, kLeft - 8, y + 4, "tick", absl::StrFormat("%.0f%%", v * 100), "end");
  }
  absl::StrAppend(&svg, "<g class=\"histogram\">\n");
  Bars(svg, kLeft, histogram_top, kPlotWidth, kHistogramHeight, top, clip.histogram, nullptr,
       /*value_labels=*/true, 13);
  absl::StrAppend(&svg, "</g>\n");
  Line(svg, kLeft, histogram_top, kLeft, histogram_top + kHistogramHeight, "axis");
  absl::StrAppend(&svg, "<text class=\"tick\" transform=\"translate(18 ",
                  Num(histogram_top + kHistogramHeight / 2),
                  ") rotate(-90)\" text-anchor=\"middle\">fraction of windows</text>\n");
  absl::StrAppend(&svg, "</svg>\n");
  return svg;
}

std::string RenderSearchSvg(const HistogramPanel& query, const std::vector<HistogramPanel>& hits) {
  constexpr int kColumns = 4;
  constexpr double kPanelWidth = 220, kBarsPanelHeight = 200, kGap = 12, kMargin = 20;
  constexpr double kHeaderHeight = 92, kPoseHeight = 80;
  bool any_poses = !query.poses.empty();
  for (const HistogramPanel& hit : hits) any_poses = any_poses || !hit.poses.empty();
  const double panel_height = kBarsPanelHeight + (any_poses ? kPoseHeight + 16 : 0);
  const int panel_count = 1 + static_cast<int>(hits.size());
  const int columns = std::min(kColumns, panel_count);
  const int rows = (panel_count + kColumns - 1) / kColumns;
  const double width = std::max(2 * kMargin + columns * kPanelWidth + (columns - 1) * kGap, 640.0);
  const double height = kHeaderHeight + rows * (panel_height + kGap) + kMargin;

  double largest = *std::max_element(query.bins.begin(), query.bins.end());
  for (const HistogramPanel& hit : hits) {
    largest = std::max(largest, *std::max_element(hit.bins.begin(), hit.bins.end()));
  }
  const double top = HistogramTop(largest);

  std::string svg;
  OpenSvg(svg, width, height, absl::StrCat("search: ", query.title));
  Text(svg, kMargin, 30, "title", absl::StrCat("Search: ", query.title));
  Text(svg, kMargin, 50, "subtitle",
       absl::StrFormat("%d hits; every panel on the same scale (0-%.0f%%); black ticks mark the "
                       "query's bins",
                       hits.size(), top * 100));
  Legend(svg, kMargin, 76, 70);

  for (int p = 0; p < panel_count; ++p) {
    const HistogramPanel& panel = p == 0 ? query : hits[p - 1];
    const double x = kMargin + (p % kColumns) * (kPanelWidth + kGap);
    const double y = kHeaderHeight + (p / kColumns) * (panel_height + kGap);
    absl::StrAppend(&svg, "<g class=\"histogram", p == 0 ? " query" : " hit", "\" data-panel=\"", p,
                    "\">\n<rect class=\"panel\" x=\"", Num(x), "\" y=\"", Num(y), "\" width=\"",
                    Num(kPanelWidth), "\" height=\"", Num(panel_height), "\" fill=\"",
                    p == 0 ? "#fff8e6" : "#fafafa", "\" stroke=\"", p == 0 ? "#e0a000" : "#cccccc",
                    "\"/>\n");
    // Long clip names are cut so that they stay inside the panel.
    std::string title = panel.title;
    if (title.size() > 28) {
      std::size_t cut = 26;
      while (cut > 0 && (static_cast<unsigned char>(title[cut]) & 0xC0) == 0x80) --cut;
      title = title.substr(0, cut) + "...";
    }
    Text(svg, x + 8, y + 18, "panel-title", title);
    Text(svg, x + 8, y + 34, "panel-subtitle", panel.subtitle);
    Bars(svg, x + 8, y + 46, kPanelWidth - 16, kBarsPanelHeight - 70, top, panel.bins,
         p == 0 ? nullptr : &query.bins, /*value_labels=*/false, 10);
    if (!panel.poses.empty()) {
      PoseRow(svg, panel.poses, /*side=*/false, x + 8, y + kBarsPanelHeight - 4, kPanelWidth - 16,
              kPoseHeight, /*time_labels=*/false);
    }
    absl::StrAppend(&svg, "</g>\n");
  }
  absl::StrAppend(&svg, "</svg>\n");
  return svg;
}

std::string RenderTimelinesSvg(absl::string_view title, const std::vector<ClipPlot>& clips) {
  constexpr double kWidth = 960, kLeft = 70, kRight = 30, kTop = 80;
  constexpr double kPlotWidth = kWidth - kLeft - kRight;
  constexpr double kRowHeight = 130, kTimelineHeight = 40;
  const double height = kTop + clips.size() * kRowHeight + 50;
  std::string svg;
  OpenSvg(svg, kWidth, height, title);
  Text(svg, kLeft, 34, "title", title);
  Text(svg, kLeft, 58, "subtitle",
       absl::StrFormat("%d clip%s; black frames mark the matches, numbered by rank", clips.size(),
                       clips.size() == 1 ? "" : "s"));
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const ClipPlot& clip = clips[c];
    const double y = kTop + c * kRowHeight;
    absl::StrAppend(&svg, "<g class=\"clip\" data-clip=\"", c, "\">\n");
    Text(svg, kLeft, y + 16, "heading",
         clip.label.empty() ? clip.name : absl::StrCat(clip.name, " (", clip.label, ")"));
    Timeline(svg, clip, kLeft, y + 34, kPlotWidth, kTimelineHeight);
    absl::StrAppend(&svg, "</g>\n");
  }
  Legend(svg, kLeft, height - 20, kPlotWidth / kSymbolCount);
  absl::StrAppend(&svg, "</svg>\n");
  return svg;
}

}  // namespace motionq::client
