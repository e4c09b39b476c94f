#include "tools/classification_report.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace motionq::tools {

ClassificationReport Score(const std::vector<std::string>& categories,
                           const std::vector<int>& truth, const std::vector<int>& predicted) {
  const int n = static_cast<int>(categories.size());
  std::vector<int> clips(n, 0), predicted_count(n, 0), correct(n, 0);
  int total_correct = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    ++clips[truth[i]];
    if (predicted[i] >= 0) ++predicted_count[predicted[i]];
    if (predicted[i] == truth[i]) {
      ++correct[truth[i]];
      ++total_correct;
    }
  }
  ClassificationReport report;
  for (int c = 0; c < n; ++c) {
    CategoryScore score{categories[c], clips[c], 0, 0};
    if (predicted_count[c] > 0) score.precision = double(correct[c]) / predicted_count[c];
    if (clips[c] > 0) score.recall = double(correct[c]) / clips[c];
    report.average_precision += score.precision / n;
    report.average_recall += score.recall / n;
    report.categories.push_back(score);
  }
  report.accuracy = truth.empty() ? 0 : double(total_correct) / truth.size();
  return report;
}

MultiRunReport Combine(std::vector<ClassificationReport> runs) {
  MultiRunReport combined;
  combined.mean = runs.front();
  const double count = static_cast<double>(runs.size());
  auto spread = [&runs](double ClassificationReport::*field) {
    double lo = runs.front().*field, hi = lo;
    for (const ClassificationReport& run : runs) {
      lo = std::min(lo, run.*field);
      hi = std::max(hi, run.*field);
    }
    return hi - lo;
  };
  combined.precision_spread = spread(&ClassificationReport::average_precision);
  combined.recall_spread = spread(&ClassificationReport::average_recall);
  combined.accuracy_spread = spread(&ClassificationReport::accuracy);
  ClassificationReport& mean = combined.mean;
  mean.average_precision = mean.average_recall = mean.accuracy = 0;
  for (CategoryScore& category : mean.categories) category.precision = category.recall = 0;
  for (const ClassificationReport& run : runs) {
    mean.average_precision += run.average_precision / count;
    mean.average_recall += run.average_recall / count;
    mean.accuracy += run.accuracy / count;
    for (size_t c = 0; c < mean.categories.size(); ++c) {
      mean.categories[c].precision += run.categories[c].precision / count;
      mean.categories[c].recall += run.categories[c].recall / count;
    }
  }
  combined.runs = std::move(runs);
  return combined;
}

std::string FormatTable(const MultiRunReport& report, const std::string& title,
                        const std::vector<unsigned long long>& seeds) {
  std::string out = absl::StrCat(title, "\n");
  absl::StrAppendFormat(&out, "%-4s %-20s %6s %10s %10s\n", "#", "category", "clips", "precision",
                        "recall");
  int index = 1;
  for (const CategoryScore& c : report.mean.categories) {
    absl::StrAppendFormat(&out, "%-4d %-20s %6d %10.4f %10.4f\n", index++, c.name, c.clips,
                          c.precision, c.recall);
  }
  absl::StrAppendFormat(&out, "%-4s %-20s %6s %10.4f %10.4f\n", "", "average", "",
                        report.mean.average_precision, report.mean.average_recall);
  absl::StrAppendFormat(&out, "overall accuracy %.4f\n", report.mean.accuracy);
  if (report.runs.size() > 1) {
    absl::StrAppendFormat(&out,
                          "mean over %d seeds; spread (max - min): precision %.4f, "
                          "recall %.4f, accuracy %.4f\n",
                          static_cast<int>(report.runs.size()), report.precision_spread,
                          report.recall_spread, report.accuracy_spread);
    for (size_t r = 0; r < report.runs.size(); ++r) {
      absl::StrAppendFormat(&out, "  seed %llu: precision %.4f recall %.4f accuracy %.4f\n",
                            seeds[r], report.runs[r].average_precision,
                            report.runs[r].average_recall, report.runs[r].accuracy);
    }
  }
  return out;
}

namespace {

// Figures to six decimals, as the table prints four: a file of figures stays readable.
double Rounded(double value) { return std::round(value * 1e6) / 1e6; }

nlohmann::ordered_json AveragesJson(const ClassificationReport& run) {
  return {{"average_precision", Rounded(run.average_precision)},
          {"average_recall", Rounded(run.average_recall)},
          {"accuracy", Rounded(run.accuracy)}};
}

}  // namespace

std::string FormatJson(const MultiRunReport& report, const nlohmann::ordered_json& configuration) {
  nlohmann::ordered_json json = AveragesJson(report.mean);
  json["runs"] = report.runs.size();
  json["spread"] = {{"average_precision", Rounded(report.precision_spread)},
                    {"average_recall", Rounded(report.recall_spread)},
                    {"accuracy", Rounded(report.accuracy_spread)}};
  json["configuration"] = configuration;
  json["categories"] = nlohmann::ordered_json::array();
  for (const CategoryScore& category : report.mean.categories) {
    json["categories"].push_back({{"name", category.name},
                                  {"clips", category.clips},
                                  {"precision", Rounded(category.precision)},
                                  {"recall", Rounded(category.recall)}});
  }
  json["per_seed"] = nlohmann::ordered_json::array();
  for (const ClassificationReport& run : report.runs) json["per_seed"].push_back(AveragesJson(run));
  return json.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace motionq::tools
