#include "client/cli/proto_text.h"

#include <gtest/gtest.h>

#include <cmath>

namespace motionq::cli {
namespace {

TEST(ProtoTextTest, JsonTextIsOneLineOfValidUtf8WithNullForNonFiniteNumbers) {
  const Json json = {
      {"name", std::string("bad \xff byte")}, {"nan", std::nan("")}, {"quote", "say \"hi\"\n"}};
  EXPECT_EQ(JsonText(json),
            "{\"name\":\"bad \xef\xbf\xbd byte\",\"nan\":null,\"quote\":\"say \\\"hi\\\"\\n\"}");
}

TEST(ProtoTextTest, ClipJsonHasEveryMemberInOrder) {
  v1::ClipSummary clip;
  clip.set_clip_id(7);
  clip.set_name("07_01.amc");
  clip.set_fps(60);
  clip.set_frame_count(120);
  v1::Tag* tag = clip.add_tags();
  tag->set_key("side");
  tag->set_value("left");
  clip.mutable_histogram()->add_bins(0.25);
  const Json json = ClipJson(clip);
  std::vector<std::string> keys;
  for (const auto& [key, value] : json.items()) keys.push_back(key);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"id", "name", "label", "subject", "tags", "fps", "frames",
                                      "duration_seconds", "windows", "format", "skeleton_id",
                                      "created_at", "codebook_version", "histogram"}));
  EXPECT_EQ(json["duration_seconds"], 2.0);
  EXPECT_EQ(json["tags"]["side"], "left");
  EXPECT_TRUE(json["created_at"].is_null());
  EXPECT_EQ(json["histogram"]["null"], 0.25);
  EXPECT_EQ(json["histogram"]["TAL"], 0.0);  // bins the message leaves out are 0
}

TEST(ProtoTextTest, MetricAndRerankNamesComeFromTheSharedTableOldNamesIncluded) {
  EXPECT_EQ(MetricName(v1::METRIC_CHI_SQUARE), "chi-square");
  EXPECT_EQ(MetricName(v1::METRIC_UNSPECIFIED), "default");
  EXPECT_EQ(*ParseMetric("chi-square"), v1::METRIC_CHI_SQUARE);
  EXPECT_EQ(*ParseMetric("chi2"), v1::METRIC_CHI_SQUARE);
  EXPECT_EQ(*ParseMetric("intersection"), v1::METRIC_INTERSECTION);
  EXPECT_EQ(ParseMetric("cosine").status().message(),
            "--metric: expected l1, l2, chi-square or intersection, got \"cosine\"");
  EXPECT_EQ(RerankName(v1::RERANK_DTW_SYMBOLS), "dtw-symbols");
  EXPECT_EQ(*ParseRerank("none"), v1::RERANK_NONE);
  EXPECT_FALSE(ParseRerank("dtw").ok());
}

}  // namespace
}  // namespace motionq::cli
