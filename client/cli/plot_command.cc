// plot: a stored clip's symbol timeline above its histogram, as SVG.
#include <string>

#include "absl/strings/str_cat.h"
#include "client/cli/command.h"
#include "client/cli/exit_code.h"
#include "client/cli/proto_text.h"
#include "client/json_writer.h"
#include "client/svg_plot.h"

namespace motionq::cli {
namespace {

int RunPlot(CommandContext& context, const ParsedArgs& args) {
  if (args.positionals().size() != 1) {
    return UsageError(context, absl::StrCat("expected one clip ID, got ", args.positionals().size(),
                                            " arguments"));
  }
  const absl::StatusOr<int64_t> id = ParseInt(args.positionals()[0], "clip ID", 1, INT64_MAX);
  if (!id.ok()) return UsageError(context, id.status().message());
  if (!args.Has("out")) return UsageError(context, "--out FILE.svg is required");

  absl::StatusOr<v1::GetClipResponse> response = context.client.GetClip(*id);
  if (!response.ok()) return ReportError(context, absl::StrCat("plot ", *id), response.status());
  absl::StatusOr<v1::GetStatsResponse> stats = context.client.GetStats();
  if (!stats.ok()) return ReportError(context, absl::StrCat("plot ", *id), stats.status());

  const v1::ClipSummary& clip = response->clip();
  client::ClipPlot plot{.name = clip.name(),
                        .label = clip.label(),
                        .fps = clip.fps(),
                        .frame_count = clip.frame_count(),
                        .runs = {},
                        .histogram = HistogramBinsOf(clip.histogram())};
  for (const v1::SymbolRun& run : response->symbols()) {
    plot.runs.push_back({.symbol = run.symbol(), .length = run.length()});
  }
  // The windows' timing is the active codebook's; a clip quantized by another version (a
  // training run between the two calls) is drawn with its windows spread evenly instead.
  if (stats->active_codebook_version() == clip.codebook_version()) {
    plot.window_seconds = stats->active_codebook().features().window_seconds();
    plot.stride_seconds = stats->active_codebook().features().stride_seconds();
  }
  const std::string out_path = args.Get("out");
  const absl::Status written = WriteTextFile(out_path, client::RenderClipSvg(plot));
  if (!written.ok()) return ReportError(context, absl::StrCat("plot ", *id), written);
  if (context.json) {
    client::JsonWriter json;
    json.BeginObject()
        .Key("id")
        .Int(*id)
        .Key("out")
        .String(out_path)
        .Key("runs")
        .Uint(plot.runs.size())
        .Key("bars")
        .Int(client::kSymbolCount)
        .EndObject();
    context.out << json.text() << "\n";
  } else {
    context.out << "wrote " << out_path << " (" << plot.runs.size() << " runs, "
                << client::kSymbolCount << " histogram bars)\n";
  }
  return kExitOk;
}

}  // namespace

Command PlotCommand() {
  return {.name = "plot",
          .brief = "draw a clip's symbol timeline and histogram as SVG",
          .usage = "plot ID --out FILE.svg",
          .summary =
              "Draws a stored clip as SVG: its symbol timeline (time on x, one colour "
              "per symbol) above its 8-bin symbol histogram, with name, label and "
              "duration.",
          .flags = {{"out", 'o', "FILE.svg", "where to write the picture (required)"}},
          .run = RunPlot};
}

}  // namespace motionq::cli
