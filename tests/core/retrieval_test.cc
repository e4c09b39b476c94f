#include "core/retrieval.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/quantization.h"

namespace motionq {
namespace {

RetrievalItem RandomItem(std::mt19937_64& rng) {
  RetrievalItem item;
  std::normal_distribution<double> normal(0, 1);
  item.features.resize(10 + static_cast<int>(rng() % 30), 3);
  for (Eigen::Index i = 0; i < item.features.size(); ++i) item.features.data()[i] = normal(rng);
  item.symbols.resize(item.features.rows());
  for (Symbol& s : item.symbols) s = static_cast<Symbol>(rng() % kSymbolCount);
  item.histogram = HistogramOf(std::span<const Symbol>(item.symbols));
  return item;
}

class RetrievalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937_64 rng(21);
    for (int i = 0; i < 60; ++i) {
      items_.push_back(RandomItem(rng));
      ASSERT_TRUE(index_.Add(i, items_.back()).ok());
    }
    query_ = RandomItem(rng);
  }
  std::vector<RetrievalItem> items_;
  RetrievalIndex index_;
  RetrievalItem query_;
};

TEST_F(RetrievalTest, WithoutRerankingItIsHistogramKnn) {
  RetrievalOptions options;
  options.rerank = Rerank::kNone;
  HistogramIndex histograms;
  for (size_t i = 0; i < items_.size(); ++i)
    ASSERT_TRUE(histograms.Add(i, items_[i].histogram).ok());
  EXPECT_EQ(index_.Search(query_, 5, options),
            histograms.Search(query_.histogram, 5, options.metric));
}

TEST_F(RetrievalTest, RerankingSortsTheHistogramCandidatesByDtw) {
  for (Rerank rerank : {Rerank::kDtwFeatures, Rerank::kDtwSymbols}) {
    RetrievalOptions options;
    options.rerank = rerank;
    options.candidates = 12;
    const std::vector<Neighbor> got = index_.Search(query_, 4, options);
    // Reference: DTW over exactly the 12 histogram candidates, sorted by (distance, id).
    HistogramIndex histograms;
    for (size_t i = 0; i < items_.size(); ++i) {
      ASSERT_TRUE(histograms.Add(i, items_[i].histogram).ok());
    }
    std::vector<Neighbor> want;
    for (const Neighbor& c : histograms.Search(query_.histogram, 12, options.metric)) {
      const RetrievalItem& item = items_[c.id];
      const double d = rerank == Rerank::kDtwSymbols
                           ? DtwDistance(query_.symbols, item.symbols, options.dtw)
                           : DtwDistance(query_.features, item.features, options.dtw);
      want.push_back({c.id, d});
    }
    std::sort(want.begin(), want.end(), [](const Neighbor& a, const Neighbor& b) {
      return a.distance < b.distance || (a.distance == b.distance && a.id < b.id);
    });
    want.resize(4);
    ASSERT_EQ(got.size(), 4u);
    for (size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(got[i].id, want[i].id) << RerankName(rerank) << " rank " << i;
      EXPECT_DOUBLE_EQ(got[i].distance, want[i].distance);
    }
  }
}

TEST_F(RetrievalTest, ExcludedClipIsNeverReturned) {
  RetrievalOptions options;
  const RetrievalItem& self = items_[7];
  const std::vector<Neighbor> with = index_.Search(self, 1, options);
  ASSERT_EQ(with[0].id, 7);
  EXPECT_EQ(with[0].distance, 0.0);
  const std::vector<Neighbor> without = index_.Search(self, 3, options, 7);
  for (const Neighbor& n : without) EXPECT_NE(n.id, 7);
  EXPECT_EQ(index_.Add(7, self).code(), absl::StatusCode::kAlreadyExists);
}

TEST(RerankTest, NamesRoundTrip) {
  for (Rerank r : {Rerank::kNone, Rerank::kDtwFeatures, Rerank::kDtwSymbols}) {
    EXPECT_EQ(*ParseRerank(RerankName(r)), r);
  }
  EXPECT_FALSE(ParseRerank("lcss").ok());
}

}  // namespace
}  // namespace motionq
