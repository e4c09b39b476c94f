// Scores of a leave-one-out classification: per-category precision and recall (the paper's
// Table 1 layout), their unweighted averages, and overall accuracy; averaged over several runs
// (seeds) with the spread of the averages.
#ifndef MOTIONQ_TOOLS_CLASSIFICATION_REPORT_H_
#define MOTIONQ_TOOLS_CLASSIFICATION_REPORT_H_

#include <string>
#include <vector>

#include "nlohmann/json.hpp"

namespace motionq::tools {

struct CategoryScore {
  std::string name;
  int clips = 0;
  double precision = 0;  // 0 when nothing was predicted as this category
  double recall = 0;
};

struct ClassificationReport {
  std::vector<CategoryScore> categories;
  double average_precision = 0;
  double average_recall = 0;
  double accuracy = 0;
};

// truth[i], predicted[i] index `categories`.
ClassificationReport Score(const std::vector<std::string>& categories,
                           const std::vector<int>& truth, const std::vector<int>& predicted);

struct MultiRunReport {
  ClassificationReport mean;  // per-category and average figures averaged over runs
  std::vector<ClassificationReport> runs;
  double precision_spread = 0;  // max - min of average_precision over runs
  double recall_spread = 0;
  double accuracy_spread = 0;
};

MultiRunReport Combine(std::vector<ClassificationReport> runs);

// The Table 1 layout, plus per-run lines when there are several runs.
std::string FormatTable(const MultiRunReport& report, const std::string& title,
                        const std::vector<unsigned long long>& seeds);
// One JSON object, indented: average_precision, average_recall, accuracy, runs, spread,
// `configuration` (as given), categories[] and per_seed[]; figures rounded to six decimals.
std::string FormatJson(const MultiRunReport& report, const nlohmann::ordered_json& configuration);

}  // namespace motionq::tools

#endif  // MOTIONQ_TOOLS_CLASSIFICATION_REPORT_H_
