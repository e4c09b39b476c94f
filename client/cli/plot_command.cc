// plot: a stored clip's symbol timeline above its histogram, as SVG.
#include <string>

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
};

int RunPlot(CommandContext& context, const PlotFlags& flags) {
  const int64_t id = flags.id;
  absl::StatusOr<v1::GetClipResponse> response = context.client.GetClip(id);
  if (!response.ok()) return ReportError(context, absl::StrCat("plot ", id), response.status());
  absl::StatusOr<v1::GetStatsResponse> stats = context.client.GetStats();
  if (!stats.ok()) return ReportError(context, absl::StrCat("plot ", id), stats.status());

  const client::ClipPlot plot = ClipPlotOf(*response, &*stats);
  const std::string& out_path = flags.out;
  const absl::Status written = WriteFile(out_path, client::RenderClipSvg(plot));
  if (!written.ok()) return ReportError(context, absl::StrCat("plot ", id), written);
  if (context.json) {
    context.out << JsonText({{"id", id},
                             {"out", out_path},
                             {"runs", plot.runs.size()},
                             {"bars", client::kSymbolCount}})
                << "\n";
  } else {
    context.out << "wrote " << out_path << " (" << plot.runs.size() << " runs, "
                << client::kSymbolCount << " histogram bars)\n";
  }
  return kExitOk;
}

}  // namespace

Command PlotCommand() {
  return {
      .name = "plot",
      .brief = "draw a clip's symbol timeline and histogram as SVG",
      .usage = "plot ID --out FILE.svg",
      .summary =
          "Draws a stored clip as SVG: its symbol timeline (time on x, one colour "
          "per symbol) above its 8-bin symbol histogram, with name, label and "
          "duration.",
      .declare = [](CLI::App& app) -> CommandRunner {
        auto flags = std::make_shared<PlotFlags>();
        AddInteger(app, "ID", &flags->id, 1, INT64_MAX, "ID", "the clip's id")->required();
        AddText(app, "-o,--out", &flags->out, "FILE.svg", "where to write the picture")->required();
        return [flags](CommandContext& context) { return RunPlot(context, *flags); };
      }};
}

}  // namespace motionq::cli
