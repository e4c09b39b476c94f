// plot: a stored clip's symbol timeline above its histogram, as SVG, optionally with the
// segment-search matches of a `find --json` result marked on the timeline.
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/cli/command.h"
#include "client/cli/exit_code.h"
#include "client/cli/proto_text.h"
#include "client/svg_plot.h"
#include "util/file.h"

namespace motionq::cli {
namespace {

struct PlotFlags {
  int64_t id = 0;
  std::string out;
  std::string matches;  // a `find --json` output; empty: no marks
  int poses = 0;        // stick figures above the timeline; 0: none
};

// The matches in `path` (the JSON `find --json` prints) that lie in clip `id`, labelled by
// rank. INVALID_ARGUMENT naming the file and what was expected when it is not such a result.
absl::StatusOr<std::vector<client::TimeMark>> ReadMatchMarks(const std::string& path, int64_t id) {
  absl::StatusOr<std::string> text = ReadFile(path);
  if (!text.ok()) return text.status();
  const Json json = Json::parse(*text, nullptr, /*allow_exceptions=*/false);
  const auto invalid = [&path](absl::string_view what) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": expected the output of motionq find --json: ", what));
  };
  if (json.is_discarded()) return invalid("not JSON");
  if (!json.is_object() || !json.contains("matches") || !json["matches"].is_array()) {
    return invalid("no \"matches\" list");
  }
  std::vector<client::TimeMark> marks;
  int index = 0;
  for (const Json& match : json["matches"]) {
    ++index;
    const auto number = [&match](const char* key) {
      return match.is_object() && match.contains(key) && match[key].is_number();
    };
    if (!number("id") || !number("start_seconds") || !number("end_seconds")) {
      return invalid(
          absl::StrCat("match ", index, " lacks a numeric id, start_seconds or end_seconds"));
    }
    if (match["id"].get<int64_t>() != id) continue;
    const int rank = number("rank") ? match["rank"].get<int>() : index;
    marks.push_back({match["start_seconds"].get<double>(), match["end_seconds"].get<double>(),
                     absl::StrCat("#", rank)});
  }
  return marks;
}

int RunPlot(CommandContext& context, const PlotFlags& flags) {
  const int64_t id = flags.id;
  absl::StatusOr<v1::GetClipResponse> response = context.client.GetClip(id);
  if (!response.ok()) return ReportError(context, absl::StrCat("plot ", id), response.status());
  absl::StatusOr<v1::GetStatsResponse> stats = context.client.GetStats();
  if (!stats.ok()) return ReportError(context, absl::StrCat("plot ", id), stats.status());

  client::ClipPlot plot = ClipPlotOf(*response, &*stats);
  if (flags.poses > 0) {
    absl::StatusOr<v1::StickFigures> poses =
        context.client.GetPoses(id, static_cast<uint32_t>(flags.poses));
    if (!poses.ok()) return ReportError(context, absl::StrCat("plot ", id), poses.status());
    plot.poses = PoseStripOf(*poses);
  }
  if (!flags.matches.empty()) {
    absl::StatusOr<std::vector<client::TimeMark>> marks = ReadMatchMarks(flags.matches, id);
    if (!marks.ok()) return ReportError(context, absl::StrCat("plot ", id), marks.status());
    plot.marks = *std::move(marks);
  }
  const std::string& out_path = flags.out;
  const absl::Status written = WriteFile(out_path, client::RenderClipSvg(plot));
  if (!written.ok()) return ReportError(context, absl::StrCat("plot ", id), written);
  if (context.json) {
    context.out << JsonText({{"id", id},
                             {"out", out_path},
                             {"runs", plot.runs.size()},
                             {"bars", client::kSymbolCount},
                             {"marks", plot.marks.size()},
                             {"poses", plot.poses.poses.size()}})
                << "\n";
  } else {
    context.out << "wrote " << out_path << " (" << plot.runs.size() << " runs, "
                << client::kSymbolCount << " histogram bars";
    if (!flags.matches.empty()) context.out << ", " << plot.marks.size() << " matches marked";
    if (flags.poses > 0) context.out << ", " << plot.poses.poses.size() << " poses";
    context.out << ")\n";
  }
  return kExitOk;
}

}  // namespace

Command PlotCommand() {
  return {
      .name = "plot",
      .brief = "draw a clip's symbol timeline and histogram as SVG",
      .usage = "plot ID --out FILE.svg [--poses N] [--matches FIND.json]",
      .summary =
          "Draws a stored clip as SVG: its symbol timeline (time on x, one colour "
          "per symbol) above its 8-bin symbol histogram, with name, label and "
          "duration. With --poses N, N stick figures evenly spaced in time, front and side "
          "view, body parts in their symbols' colours, above the timeline. With --matches, the "
          "clip's matches in a saved `motionq find --json` "
          "result are marked on the timeline with their ranks.",
      .declare = [](CLI::App& app) -> CommandRunner {
        auto flags = std::make_shared<PlotFlags>();
        AddInteger(app, "ID", &flags->id, 1, INT64_MAX, "ID", "the clip's id")->required();
        AddText(app, "-o,--out", &flags->out, "FILE.svg", "where to write the picture")->required();
        AddInteger(app, "--poses", &flags->poses, 0, 64, "N",
                   "draw N stick-figure poses above the timeline (from the stored clip)");
        AddText(app, "--matches", &flags->matches, "FILE.json",
                "mark this clip's matches from the output of find --json");
        return [flags](CommandContext& context) { return RunPlot(context, *flags); };
      }};
}

}  // namespace motionq::cli
