// search: nearest stored clips to a stored clip (--id) or to an example clip (--asf/--amc or
// --bvh).
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/cli/command.h"
#include "client/cli/exit_code.h"
#include "client/cli/proto_text.h"
#include "client/svg_plot.h"
#include "client/table_printer.h"
#include "util/file.h"
#include "util/option_names.h"

namespace motionq::cli {
namespace {

std::string DistanceText(double distance) { return absl::StrFormat("%.6f", distance); }

void PrintJson(CommandContext& context, const v1::SearchResponse& response,
               const std::string& query_name, int64_t query_id, const std::string& svg_path) {
  Json query = Json::object();
  if (query_id > 0) query["id"] = query_id;
  query["name"] = query_name;
  query["histogram"] = HistogramJson(response.query_histogram());
  query["symbols"] = SymbolsJson(response.query_symbols());
  Json hits = Json::array();
  int rank = 0;
  for (const v1::SearchHit& hit : response.hits()) {
    hits.push_back({{"rank", ++rank},
                    {"id", hit.clip_id()},
                    {"name", hit.name()},
                    {"label", hit.label()},
                    {"distance", hit.distance()},
                    {"histogram_distance", hit.histogram_distance()},
                    {"histogram", HistogramJson(hit.histogram())}});
  }
  Json json = {{"query", std::move(query)},
               {"metric", std::string(MetricName(response.metric()))},
               {"rerank", std::string(RerankName(response.rerank()))},
               {"codebook_version", response.codebook_version()},
               {"hits", std::move(hits)}};
  if (!svg_path.empty()) json["svg"] = svg_path;
  context.out << JsonText(json) << "\n";
}

constexpr uint32_t kPanelPoses = 4;

// Stick figures of a stored clip for its panel; none, with a note on `err`, when the server
// cannot give them (a clip stored without its bytes).
client::PoseStrip PanelPoses(CommandContext& context, int64_t clip_id) {
  absl::StatusOr<v1::StickFigures> poses = context.client.GetPoses(clip_id, kPanelPoses);
  if (!poses.ok()) {
    context.err << "motionq: no poses for clip " << clip_id << ": " << poses.status().message()
                << "\n";
    return {};
  }
  return PoseStripOf(*poses);
}

// `query_id` 0: the query is an example, not stored; its poses came with the response.
absl::Status WriteSvg(CommandContext& context, const v1::SearchResponse& response,
                      const std::string& query_name, int64_t query_id, const std::string& path) {
  client::HistogramPanel query{
      .title = absl::StrCat("query ", query_name),
      .subtitle = absl::StrCat(MetricName(response.metric()), ", ", response.hits_size(), " hits"),
      .bins = HistogramBinsOf(response.query_histogram()),
      .poses = query_id > 0 ? PanelPoses(context, query_id) : PoseStripOf(response.query_poses())};
  std::vector<client::HistogramPanel> hits;
  int rank = 0;
  for (const v1::SearchHit& hit : response.hits()) {
    hits.push_back(
        {.title = absl::StrFormat("#%d %s", ++rank, hit.name()),
         .subtitle = absl::StrFormat("id %d  %s  d=%.4f", hit.clip_id(),
                                     hit.label().empty() ? "-" : hit.label(), hit.distance()),
         .bins = HistogramBinsOf(hit.histogram()),
         .poses = PanelPoses(context, hit.clip_id())});
  }
  return WriteFile(path, client::RenderSearchSvg(query, hits));
}

struct SearchFlags {
  int64_t id = 0;  // 0: not given
  ExampleClipFlags example;
  int top_k = 5;
  std::string metric = "chi-square";
  std::string rerank = "dtw-features";
  int rerank_candidates = 0;
  double band = 0;  // 0: the server's
  FilterFlags filter;
  bool include_self = false;
  std::string svg;
};

int RunSearch(CommandContext& context, const SearchFlags& flags) {
  const bool by_id = flags.id > 0;
  if (by_id == flags.example.given()) {
    return UsageError(context, "give either --id ID, or --bvh FILE, or both --asf and --amc");
  }
  if (absl::Status checked = CheckExampleClipFlags(flags.example); !checked.ok()) {
    return UsageError(context, checked.message());
  }
  absl::StatusOr<v1::ClipFilter> filter = ParseFilter(flags.filter);
  if (!filter.ok()) return UsageError(context, filter.status().message());
  v1::SearchOptions options;
  options.set_top_k(static_cast<uint32_t>(flags.top_k));
  options.set_metric(ParseMetric(flags.metric).value_or(v1::METRIC_UNSPECIFIED));
  options.set_rerank(ParseRerank(flags.rerank).value_or(v1::RERANK_UNSPECIFIED));
  options.set_rerank_candidates(static_cast<uint32_t>(flags.rerank_candidates));
  options.set_band(flags.band);
  *options.mutable_filter() = *filter;
  options.set_include_self(flags.include_self);
  const int64_t id = flags.id;

  absl::StatusOr<v1::SearchResponse> response;
  std::string query_name;
  if (by_id) {
    query_name = absl::StrCat("clip ", id);
    v1::SearchByIdRequest request;
    request.set_clip_id(id);
    *request.mutable_options() = options;
    response = context.client.SearchById(request);
  } else {
    query_name = flags.example.clip_name();
    v1::ExampleMetadata metadata;
    if (absl::Status described = DescribeExampleClip(flags.example, &metadata); !described.ok()) {
      return ReportError(context, "search", described);
    }
    *metadata.mutable_options() = options;
    if (!flags.svg.empty()) metadata.set_query_poses(kPanelPoses);
    response = context.client.SearchByExample(metadata, flags.example.clip_path());
  }
  if (!response.ok()) return ReportError(context, "search", response.status());

  const std::string& svg_path = flags.svg;
  if (!svg_path.empty()) {
    // The picture names the stored query clip; without its name it still shows the id.
    std::string picture_name = query_name;
    if (by_id) {
      absl::StatusOr<v1::GetClipResponse> query_clip = context.client.GetClip(id);
      if (query_clip.ok())
        picture_name = absl::StrCat(query_clip->clip().name(), " (clip ", id, ")");
    }
    const absl::Status written =
        WriteSvg(context, *response, picture_name, by_id ? id : 0, svg_path);
    if (!written.ok()) return ReportError(context, "search --svg", written);
  }
  if (context.json) {
    PrintJson(context, *response, query_name, by_id ? id : 0, svg_path);
    return kExitOk;
  }
  client::TablePrinter table({{"rank", client::TablePrinter::Align::kRight},
                              {"id", client::TablePrinter::Align::kRight},
                              {"name"},
                              {"label"},
                              {"distance", client::TablePrinter::Align::kRight}});
  int rank = 0;
  for (const v1::SearchHit& hit : response->hits()) {
    table.AddRow({absl::StrCat(++rank), absl::StrCat(hit.clip_id()), hit.name(), hit.label(),
                  DistanceText(hit.distance())});
  }
  context.out << table.Render();
  if (!svg_path.empty()) context.err << "wrote " << svg_path << "\n";
  return kExitOk;
}

}  // namespace

Command SearchCommand() {
  return {.name = "search",
          .brief = "find the clips nearest to a stored or an example clip",
          .usage =
              "search (--id ID | --asf SKELETON.asf --amc CLIP.amc | --bvh CLIP.bvh) [-k N] "
              "[options]",
          .summary =
              "Finds the stored clips nearest to a stored clip (--id) or to an example clip "
              "(--asf/--amc or --bvh, not stored). Prints rank, id, name, label and distance, "
              "closest first.",
          .declare = [](CLI::App& app) -> CommandRunner {
            auto flags = std::make_shared<SearchFlags>();
            AddInteger(app, "--id", &flags->id, 1, INT64_MAX, "ID",
                       "use the stored clip ID as the query")
                ->default_str("");
            AddExampleClipFlags(app, &flags->example);
            AddInteger(app, "-k,--top-k", &flags->top_k, 1, 1000, "N", "number of hits");
            AddChoice(app, "--metric", &flags->metric, kMetricNames, "NAME", "histogram distance");
            AddChoice(app, "--rerank", &flags->rerank, kRerankNames, "NAME",
                      "what ranks the hits: DTW over features or symbols, or none (histogram)");
            AddInteger(app, "--rerank-candidates,--candidates", &flags->rerank_candidates, 0,
                       100000, "N",
                       "0: exact DTW over every clip; N: approximate, the N nearest by "
                       "profile (mean features over 8 slices of time) ranked by DTW (faster)");
            AddNumber(app, "--band", &flags->band, 0, 1, "FRACTION",
                      "DTW Sakoe-Chiba band as a fraction of normalised time")
                ->default_str("the server's, 0.2");
            AddFilterFlags(app, &flags->filter, "only hits");
            AddSwitch(app, "--include-self", &flags->include_self,
                      "with --id: let the query clip itself be a hit");
            AddText(app, "--svg", &flags->svg, "FILE",
                    "also draw the query's histogram beside each hit's, with four poses of each "
                    "stored clip");
            return [flags](CommandContext& context) { return RunSearch(context, *flags); };
          }};
}

}  // namespace motionq::cli
