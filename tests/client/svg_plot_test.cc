#include "client/svg_plot.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <string>
#include <vector>

#include "tests/client/svg_test_util.h"

namespace motionq::client {
namespace {

using testing::FindByClass;

ClipPlot WalkPlot() {
  ClipPlot plot;
  plot.name = "07_01.amc";
  plot.label = "walk";
  plot.fps = 120;
  plot.frame_count = 316;
  // null, L x3, AL x2, L x4, TAL x1 = 11 windows.
  plot.runs = {{0, 1}, {3, 3}, {6, 2}, {3, 4}, {7, 1}};
  plot.histogram = {1 / 11.0, 0, 0, 7 / 11.0, 0, 0, 2 / 11.0, 1 / 11.0};
  plot.window_seconds = 0.5;
  plot.stride_seconds = 0.2;
  return plot;
}

TEST(SvgPlotTest, ClipPictureHasOneSegmentPerRunAndOneBarPerSymbol) {
  const ClipPlot plot = WalkPlot();
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(RenderClipSvg(plot).c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const tinyxml2::XMLElement* svg = doc.RootElement();
  ASSERT_STREQ(svg->Name(), "svg");

  const auto runs = FindByClass(svg, "rect", "run");
  ASSERT_EQ(runs.size(), plot.runs.size());
  double previous_end = runs[0]->DoubleAttribute("x");
  double width_per_window = runs[0]->DoubleAttribute("width") / plot.runs[0].length;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_STREQ(runs[i]->Attribute("data-symbol"),
                 std::string(SymbolName(plot.runs[i].symbol)).c_str());
    EXPECT_EQ(runs[i]->UnsignedAttribute("data-windows"), plot.runs[i].length);
    // Segments are contiguous in time and as wide as their windows.
    EXPECT_NEAR(runs[i]->DoubleAttribute("x"), previous_end, 0.02);
    EXPECT_NEAR(runs[i]->DoubleAttribute("width"), width_per_window * plot.runs[i].length, 0.05);
    previous_end = runs[i]->DoubleAttribute("x") + runs[i]->DoubleAttribute("width");
  }
  // The timeline stays within its frame.
  const auto frame = FindByClass(svg, "rect", "timeline-frame");
  ASSERT_EQ(frame.size(), 1u);
  EXPECT_GE(runs.front()->DoubleAttribute("x"), frame[0]->DoubleAttribute("x"));
  EXPECT_LE(previous_end,
            frame[0]->DoubleAttribute("x") + frame[0]->DoubleAttribute("width") + 0.01);

  const auto bars = FindByClass(svg, "rect", "bar");
  ASSERT_EQ(bars.size(), 8u);
  for (int s = 0; s < 8; ++s) {
    EXPECT_STREQ(bars[s]->Attribute("data-symbol"), std::string(SymbolName(s)).c_str());
    EXPECT_NEAR(bars[s]->DoubleAttribute("data-fraction"), plot.histogram[s], 1e-6);
  }
  // Bar heights are proportional to the fractions (L is 7 times null).
  EXPECT_NEAR(bars[3]->DoubleAttribute("height"), 7 * bars[0]->DoubleAttribute("height"), 0.1);
  EXPECT_EQ(bars[1]->DoubleAttribute("height"), 0.0);

  const auto legend = FindByClass(svg, "g", "legend-item");
  ASSERT_EQ(legend.size(), 8u);
  for (int s = 0; s < 8; ++s) {
    EXPECT_STREQ(legend[s]->FirstChildElement("text")->GetText(),
                 std::string(SymbolName(s)).c_str());
  }
  const auto titles = FindByClass(svg, "text", "title");
  ASSERT_EQ(titles.size(), 1u);
  EXPECT_STREQ(titles[0]->GetText(), "07_01.amc");
  const auto subtitles = FindByClass(svg, "text", "subtitle");
  ASSERT_EQ(subtitles.size(), 1u);
  EXPECT_NE(std::string(subtitles[0]->GetText()).find("walk"), std::string::npos);
  EXPECT_NE(std::string(subtitles[0]->GetText()).find("2.63 s"), std::string::npos);
}

TEST(SvgPlotTest, UnknownWindowTimingSpreadsWindowsOverTheDuration) {
  ClipPlot plot = WalkPlot();
  plot.window_seconds = plot.stride_seconds = 0;
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(RenderClipSvg(plot).c_str()), tinyxml2::XML_SUCCESS);
  const auto runs = FindByClass(doc.RootElement(), "rect", "run");
  const auto frame = FindByClass(doc.RootElement(), "rect", "timeline-frame");
  ASSERT_EQ(runs.size(), 5u);
  EXPECT_NEAR(runs.front()->DoubleAttribute("x"), frame[0]->DoubleAttribute("x"), 0.01);
  EXPECT_NEAR(runs.back()->DoubleAttribute("x") + runs.back()->DoubleAttribute("width"),
              frame[0]->DoubleAttribute("x") + frame[0]->DoubleAttribute("width"), 0.01);
}

TEST(SvgPlotTest, EscapesNamesAndStaysWellFormed) {
  ClipPlot plot = WalkPlot();
  plot.name = "a<b>&\"c'.amc";
  plot.label = "x&y\x01";
  plot.runs.clear();
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(RenderClipSvg(plot).c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  EXPECT_STREQ(FindByClass(doc.RootElement(), "text", "title")[0]->GetText(), "a<b>&\"c'.amc");
  EXPECT_TRUE(FindByClass(doc.RootElement(), "rect", "run").empty());
  EXPECT_EQ(FindByClass(doc.RootElement(), "rect", "bar").size(), 8u);
}

// A root, a head above it and an arm reaching out along x and z, standing, then crouching.
PoseStrip ThreeJointStrip() {
  PoseStrip strip;
  strip.joints = {{-1, 0}, {0, 0}, {0, 1}};
  strip.poses = {{0.0, {{0, 10, 0}, {0, 20, 0}, {8, 15, 4}}},
                 {0.5, {{0, 5, 0}, {0, 15, 0}, {8, 10, 4}}}};
  return strip;
}

TEST(SvgPlotTest, ClipPictureDrawsEachPoseInFrontAndSideViewAboveTheTimeline) {
  ClipPlot plot = WalkPlot();
  const std::string without_poses = RenderClipSvg(plot);
  plot.poses = ThreeJointStrip();
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(RenderClipSvg(plot).c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const auto poses = FindByClass(doc.RootElement(), "g", "pose");
  ASSERT_EQ(poses.size(), 4u);  // two poses, two views
  double lowest_pose_y = 0;
  for (const auto* pose : poses) {
    const auto bones = FindByClass(pose, "line", "bone");
    ASSERT_EQ(bones.size(), 2u);  // one per joint with a parent
    EXPECT_STREQ(bones[0]->Attribute("data-part"), "torso");
    EXPECT_STREQ(bones[1]->Attribute("data-part"), "arms");
    // Up is up: the head's end of the neck is drawn above the root's.
    EXPECT_LT(bones[0]->DoubleAttribute("y2"), bones[0]->DoubleAttribute("y1"));
    for (const char* y : {"y1", "y2"}) {
      lowest_pose_y = std::max(lowest_pose_y, bones[0]->DoubleAttribute(y));
    }
  }
  const std::string front = poses[0]->Attribute("data-view");
  EXPECT_EQ(front, "front");
  // The front row, then the side row, each in time order.
  EXPECT_STREQ(poses[1]->Attribute("data-view"), "front");
  EXPECT_STREQ(poses[2]->Attribute("data-view"), "side");
  // Front view: the arm goes along x (8 units right); side view: along z (4 units), at the
  // same scale, so half as far.
  const auto front_arm = FindByClass(poses[0], "line", "bone")[1];
  const auto side_arm = FindByClass(poses[2], "line", "bone")[1];
  const double front_dx = front_arm->DoubleAttribute("x2") - front_arm->DoubleAttribute("x1");
  const double side_dx = side_arm->DoubleAttribute("x2") - side_arm->DoubleAttribute("x1");
  EXPECT_GT(front_dx, 0);
  EXPECT_NEAR(side_dx, front_dx / 2, 0.02);
  EXPECT_DOUBLE_EQ(poses[1]->DoubleAttribute("data-seconds"), 0.5);
  EXPECT_DOUBLE_EQ(poses[3]->DoubleAttribute("data-seconds"), 0.5);
  // The timeline is drawn below the poses.
  for (const auto* run : FindByClass(doc.RootElement(), "rect", "run")) {
    EXPECT_GT(run->DoubleAttribute("y"), lowest_pose_y);
  }
  EXPECT_EQ(without_poses.find("class=\"pose\""), std::string::npos);
}

TEST(SvgPlotTest, SearchPanelsDrawTheirPosesWhenGiven) {
  HistogramPanel query{"query", "chi2", {1, 0, 0, 0, 0, 0, 0, 0}, ThreeJointStrip()};
  std::vector<HistogramPanel> hits = {
      {"#1 a", "walk", {1, 0, 0, 0, 0, 0, 0, 0}, {}},
      {"#2 b", "walk", {1, 0, 0, 0, 0, 0, 0, 0}, ThreeJointStrip()}};
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(RenderSearchSvg(query, hits).c_str()), tinyxml2::XML_SUCCESS);
  const auto panels = FindByClass(doc.RootElement(), "g", "histogram");
  ASSERT_EQ(panels.size(), 3u);
  EXPECT_EQ(FindByClass(panels[0], "g", "pose").size(), 2u);  // front view only
  EXPECT_EQ(FindByClass(panels[1], "g", "pose").size(), 0u);
  EXPECT_EQ(FindByClass(panels[2], "g", "pose").size(), 2u);
}

TEST(SvgPlotTest, SearchPictureHasAQueryPanelAndOnePanelPerHitWithQueryMarkers) {
  const HistogramPanel query{"query 07_01.amc", "chi2", {0.1, 0, 0, 0.6, 0, 0, 0.2, 0.1}, {}};
  std::vector<HistogramPanel> hits;
  for (int i = 0; i < 5; ++i) {
    hits.push_back({"#" + std::to_string(i + 1) + " clip",
                    "walk",
                    {0, 0.1 * i, 0, 0.5, 0, 0, 0.4 - 0.1 * i, 0.1},
                    {}});
  }
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(RenderSearchSvg(query, hits).c_str()), tinyxml2::XML_SUCCESS);
  const auto panels = FindByClass(doc.RootElement(), "g", "histogram");
  ASSERT_EQ(panels.size(), 6u);
  EXPECT_EQ(FindByClass(panels[0], "g", "query").size(), 1u);
  EXPECT_TRUE(FindByClass(panels[0], "line", "query-marker").empty());
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const auto bars = FindByClass(panels[p], "rect", "bar");
    ASSERT_EQ(bars.size(), 8u) << "panel " << p;
    for (int s = 0; s < 8; ++s) {
      const double expected = p == 0 ? query.bins[s] : hits[p - 1].bins[s];
      EXPECT_NEAR(bars[s]->DoubleAttribute("data-fraction"), expected, 1e-6);
    }
    if (p > 0) {
      EXPECT_EQ(FindByClass(panels[p], "line", "query-marker").size(), 8u);
    }
  }
}

}  // namespace
}  // namespace motionq::client
