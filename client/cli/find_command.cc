// find: where, inside the stored clips, a motion happens: segment search with a stored clip, a
// time range of one, or an example clip as the query.
#include <algorithm>
#include <map>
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

struct FindFlags {
  int64_t id = 0;    // 0: not given
  double from = -1;  // < 0: not given
  double to = -1;
  ExampleClipFlags example;
  int top_k = 10;
  int per_clip = 10;
  int64_t clip = 0;          // 0: every clip
  double max_distance = -1;  // < 0: none
  double band = 0;
  double min_length = 0;
  double max_length = 0;
  std::string sequence = "features";
  FilterFlags filter;
  std::string svg;
};

std::string SecondsText(double seconds) { return absl::StrFormat("%.2f", seconds); }

void PrintJson(CommandContext& context, const v1::FindSegmentsResponse& response,
               const std::string& query_name, const FindFlags& flags) {
  Json query = {{"name", query_name}, {"seconds", response.query_seconds()}};
  if (flags.id > 0) query["id"] = flags.id;
  Json matches = Json::array();
  int rank = 0;
  for (const v1::SegmentMatch& match : response.matches()) {
    matches.push_back({{"rank", ++rank},
                       {"id", match.clip_id()},
                       {"name", match.name()},
                       {"label", match.label()},
                       {"start_seconds", match.start_seconds()},
                       {"end_seconds", match.end_seconds()},
                       {"start_frame", match.start_frame()},
                       {"end_frame", match.end_frame()},
                       {"distance", match.distance()}});
  }
  Json json = {{"query", std::move(query)},
               {"codebook_version", response.codebook_version()},
               {"matches", std::move(matches)}};
  if (flags.clip > 0) json["repetitions"] = response.matches_size();
  if (!flags.svg.empty()) json["svg"] = flags.svg;
  context.out << JsonText(json) << "\n";
}

// One timeline per matched clip, its matches marked, in order of each clip's best match.
absl::Status WriteSvg(CommandContext& context, const v1::FindSegmentsResponse& response,
                      const std::string& query_name, const std::string& path) {
  // The windows' timing needs the stats (a write token); without them windows are spread evenly.
  absl::StatusOr<v1::GetStatsResponse> stats = context.client.GetStats();
  std::vector<int64_t> order;
  std::map<int64_t, std::vector<client::TimeMark>> marks;
  int rank = 0;
  for (const v1::SegmentMatch& match : response.matches()) {
    if (!marks.contains(match.clip_id())) order.push_back(match.clip_id());
    marks[match.clip_id()].push_back(
        {match.start_seconds(), match.end_seconds(), absl::StrCat("#", ++rank)});
  }
  std::vector<client::ClipPlot> clips;
  for (int64_t id : order) {
    absl::StatusOr<v1::GetClipResponse> clip = context.client.GetClip(id);
    if (!clip.ok()) return clip.status();
    client::ClipPlot plot = ClipPlotOf(*clip, stats.ok() ? &*stats : nullptr);
    plot.marks = std::move(marks[id]);
    clips.push_back(std::move(plot));
  }
  return WriteFile(path,
                   client::RenderTimelinesSvg(absl::StrCat("segments like ", query_name), clips));
}

int RunFind(CommandContext& context, const FindFlags& flags) {
  const bool by_id = flags.id > 0;
  if (by_id == flags.example.given()) {
    return UsageError(context, "give either --id ID, or --bvh FILE, or both --asf and --amc");
  }
  if (absl::Status checked = CheckExampleClipFlags(flags.example); !checked.ok()) {
    return UsageError(context, checked.message());
  }
  if (!by_id && (flags.from >= 0 || flags.to >= 0)) {
    return UsageError(context, "--from and --to choose a part of a stored clip (--id)");
  }
  absl::StatusOr<v1::ClipFilter> filter = ParseFilter(flags.filter);
  if (!filter.ok()) return UsageError(context, filter.status().message());
  v1::SegmentOptions options;
  options.set_top_k(static_cast<uint32_t>(flags.top_k));
  options.set_matches_per_clip(static_cast<uint32_t>(flags.per_clip));
  options.set_sequence(
      static_cast<v1::SegmentSequence>(FindOptionName(kSegmentSequenceNames, flags.sequence) + 1));
  options.set_band(flags.band);
  options.set_min_length(flags.min_length);
  options.set_max_length(flags.max_length);
  if (flags.max_distance >= 0) options.set_max_distance(flags.max_distance);
  options.set_within_clip_id(flags.clip);
  // Counting repetitions: without a threshold the matches end at their first jump in distance.
  options.set_cut_at_distance_jump(flags.clip > 0 && flags.max_distance < 0);
  *options.mutable_filter() = *filter;

  absl::StatusOr<v1::FindSegmentsResponse> response;
  std::string query_name;
  if (by_id) {
    query_name = absl::StrCat("clip ", flags.id);
    v1::FindSegmentsRequest request;
    request.set_clip_id(flags.id);
    if (flags.from >= 0) request.set_from_seconds(flags.from);
    if (flags.to >= 0) request.set_to_seconds(flags.to);
    if (flags.from >= 0 || flags.to >= 0) {
      absl::StrAppend(&query_name, " from ", flags.from >= 0 ? SecondsText(flags.from) : "start",
                      " to ", flags.to >= 0 ? SecondsText(flags.to) : "end", " s");
    }
    *request.mutable_options() = options;
    response = context.client.FindSegments(request);
  } else {
    query_name = flags.example.clip_name();
    v1::SegmentExampleMetadata metadata;
    if (absl::Status described = DescribeExampleClip(flags.example, &metadata); !described.ok()) {
      return ReportError(context, "find", described);
    }
    *metadata.mutable_options() = options;
    response = context.client.FindSegmentsByExample(metadata, flags.example.clip_path());
  }
  if (!response.ok()) return ReportError(context, "find", response.status());

  if (!flags.svg.empty()) {
    const absl::Status written = WriteSvg(context, *response, query_name, flags.svg);
    if (!written.ok()) return ReportError(context, "find --svg", written);
  }
  if (context.json) {
    PrintJson(context, *response, query_name, flags);
    return kExitOk;
  }
  client::TablePrinter table({{"rank", client::TablePrinter::Align::kRight},
                              {"clip", client::TablePrinter::Align::kRight},
                              {"name"},
                              {"start", client::TablePrinter::Align::kRight},
                              {"end", client::TablePrinter::Align::kRight},
                              {"distance", client::TablePrinter::Align::kRight}});
  int rank = 0;
  for (const v1::SegmentMatch& match : response->matches()) {
    table.AddRow({absl::StrCat(++rank), absl::StrCat(match.clip_id()), match.name(),
                  SecondsText(match.start_seconds()), SecondsText(match.end_seconds()),
                  absl::StrFormat("%.6f", match.distance())});
  }
  context.out << table.Render();
  if (flags.clip > 0) {
    // Repetitions in time order.
    std::vector<const v1::SegmentMatch*> in_time;
    for (const v1::SegmentMatch& match : response->matches()) in_time.push_back(&match);
    std::sort(in_time.begin(), in_time.end(),
              [](const auto* a, const auto* b) { return a->start_seconds() < b->start_seconds(); });
    context.out << response->matches_size() << " repetition"
                << (response->matches_size() == 1 ? "" : "s") << " in clip " << flags.clip;
    const char* separator = ": ";
    for (const v1::SegmentMatch* match : in_time) {
      context.out << separator << SecondsText(match->start_seconds()) << "-"
                  << SecondsText(match->end_seconds()) << " s";
      separator = ", ";
    }
    context.out << "\n";
  }
  if (!flags.svg.empty()) context.err << "wrote " << flags.svg << "\n";
  return kExitOk;
}

}  // namespace

Command FindCommand() {
  return {
      .name = "find",
      .brief = "find where a motion happens inside the stored clips",
      .usage =
          "find (--id ID [--from S] [--to S] | --asf SKELETON.asf --amc CLIP.amc | --bvh CLIP.bvh) "
          "[-k N] "
          "[options]",
      .summary =
          "Segment search: finds the parts of stored clips that move like the query, a stored "
          "clip (--id), a part of one (--id with --from/--to, in seconds) or an example clip "
          "(--asf/--amc or --bvh, not stored). Prints rank, clip, name, start and end in seconds "
          "and "
          "distance, closest first; a clip's matches never overlap. With --clip ID only that "
          "clip is searched and the repetitions found are counted, in time order: the matches "
          "before the first jump in distance (the first more than 1.5 times as far as the one "
          "before), or those within --max-distance when given.",
      .declare = [](CLI::App& app) -> CommandRunner {
        auto flags = std::make_shared<FindFlags>();
        AddInteger(app, "--id", &flags->id, 1, INT64_MAX, "ID",
                   "use the stored clip ID (or a part of it) as the query")
            ->default_str("");
        AddNumber(app, "--from", &flags->from, 0, 1e9, "SECONDS",
                  "with --id: the query starts here")
            ->default_str("the clip's start");
        AddNumber(app, "--to", &flags->to, 0, 1e9, "SECONDS", "with --id: the query ends here")
            ->default_str("the clip's end");
        AddExampleClipFlags(app, &flags->example);
        AddInteger(app, "-k,--top-k", &flags->top_k, 1, 1000, "N", "number of matches");
        AddInteger(app, "--per-clip", &flags->per_clip, 1, 1000, "N", "most matches from one clip");
        AddInteger(app, "--clip", &flags->clip, 1, INT64_MAX, "ID",
                   "search only this clip and count the repetitions")
            ->default_str("every clip");
        AddNumber(app, "--max-distance", &flags->max_distance, 0, 1e9, "D",
                  "drop matches farther than D")
            ->default_str("none");
        AddNumber(app, "--band", &flags->band, 0, 1, "FRACTION",
                  "DTW band relative to the query's length")
            ->default_str("the server's");
        AddNumber(app, "--min-length", &flags->min_length, 0, 1, "FRACTION",
                  "shortest match, as a fraction of the query's length")
            ->default_str("the server's");
        AddNumber(app, "--max-length", &flags->max_length, 0, 10, "MULTIPLE",
                  "longest match, as a multiple of the query's length")
            ->default_str("the server's");
        AddChoice(app, "--sequence", &flags->sequence, kSegmentSequenceNames, "NAME",
                  "what DTW compares");
        AddFilterFlags(app, &flags->filter, "only clips");
        AddText(app, "--svg", &flags->svg, "FILE",
                "also draw each matched clip's timeline with its matches marked");
        return [flags](CommandContext& context) { return RunFind(context, *flags); };
      }};
}

}  // namespace motionq::cli
