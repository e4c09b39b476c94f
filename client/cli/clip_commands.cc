// upload, get, list and delete.
#include <google/protobuf/util/time_util.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/cli/command.h"
#include "client/cli/exit_code.h"
#include "client/cli/proto_text.h"
#include "client/json_writer.h"
#include "client/table_printer.h"

namespace motionq::cli {
namespace {

using client::JsonWriter;
using client::TablePrinter;

absl::StatusOr<int64_t> ClipIdArgument(const ParsedArgs& args) {
  if (args.positionals().size() != 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("expected one clip ID, got ", args.positionals().size(), " arguments"));
  }
  return ParseInt(args.positionals()[0], "clip ID", 1, INT64_MAX);
}

std::string TagsText(const google::protobuf::RepeatedPtrField<v1::Tag>& tags) {
  if (tags.empty()) return "(none)";
  return absl::StrJoin(tags, " ", [](std::string* out, const v1::Tag& tag) {
    absl::StrAppend(out, tag.key(), "=", tag.value());
  });
}

int RunUpload(CommandContext& context, const ParsedArgs& args) {
  if (!args.positionals().empty()) {
    return UsageError(context, absl::StrCat("unexpected argument \"", args.positionals()[0], "\""));
  }
  if (!args.Has("asf") || !args.Has("amc"))
    return UsageError(context, "--asf and --amc are required");
  const absl::StatusOr<double> fps = args.GetDouble("fps", 120, 1, 10000);
  if (!fps.ok()) return UsageError(context, fps.status().message());
  absl::StatusOr<std::vector<v1::Tag>> tags = ParseTags(args);
  if (!tags.ok()) return UsageError(context, tags.status().message());

  const std::string amc_path = args.Get("amc");
  absl::StatusOr<std::string> asf_text = ReadTextFile(args.Get("asf"));
  if (!asf_text.ok()) return ReportError(context, "upload", asf_text.status());
  v1::ClipMetadata metadata;
  metadata.set_name(args.Get("name", std::filesystem::path(amc_path).filename().string()));
  metadata.set_asf_text(*std::move(asf_text));
  metadata.set_fps(*fps);
  metadata.set_label(args.Get("label"));
  metadata.set_subject(args.Get("subject"));
  for (v1::Tag& tag : *tags) *metadata.add_tags() = std::move(tag);

  absl::StatusOr<v1::UploadClipResponse> response = context.client.UploadClip(metadata, amc_path);
  if (!response.ok())
    return ReportError(context, absl::StrCat("upload ", amc_path), response.status());
  uint64_t windows = 0;
  for (const v1::SymbolRun& run : response->symbols()) windows += run.length();
  if (context.json) {
    JsonWriter json;
    json.BeginObject()
        .Key("id")
        .Int(response->clip_id())
        .Key("created")
        .Bool(response->created())
        .Key("name")
        .String(metadata.name())
        .Key("label")
        .String(metadata.label())
        .Key("subject")
        .String(metadata.subject())
        .Key("frames")
        .Uint(response->frame_count())
        .Key("windows")
        .Uint(windows)
        .Key("skeleton_id")
        .Int(response->skeleton_id())
        .Key("codebook_version")
        .Int(response->codebook_version())
        .Key("histogram");
    WriteHistogramJson(json, response->histogram());
    json.Key("symbols");
    WriteSymbolsJson(json, response->symbols());
    json.EndObject();
    context.out << json.text() << "\n";
    return kExitOk;
  }
  context.out << absl::StrFormat(
      "id         %d (%s)\nname       %s\nframes     %d (%s)\nwindows    %d\n"
      "skeleton   %d\ncodebook   %d\nsymbols    %s\nhistogram  %s\n",
      response->clip_id(), response->created() ? "new" : "already stored", metadata.name(),
      response->frame_count(), DurationText(response->frame_count(), *fps), windows,
      response->skeleton_id(), response->codebook_version(), RunLengthText(response->symbols()),
      HistogramText(response->histogram()));
  return kExitOk;
}

int RunGet(CommandContext& context, const ParsedArgs& args) {
  absl::StatusOr<int64_t> id = ClipIdArgument(args);
  if (!id.ok()) return UsageError(context, id.status().message());
  absl::StatusOr<v1::GetClipResponse> response = context.client.GetClip(*id);
  if (!response.ok()) return ReportError(context, absl::StrCat("get ", *id), response.status());
  const v1::ClipSummary& clip = response->clip();
  if (context.json) {
    JsonWriter json;
    json.BeginObject();
    WriteClipMembersJson(json, clip);
    json.Key("symbols");
    WriteSymbolsJson(json, response->symbols());
    json.EndObject();
    context.out << json.text() << "\n";
    return kExitOk;
  }
  context.out << absl::StrFormat(
      "id         %d\nname       %s\nlabel      %s\nsubject    %s\ntags       %s\n"
      "frames     %d at %g fps (%s)\nwindows    %d\nskeleton   %d\ncreated    %s\n"
      "codebook   %d\nsymbols    %s\nhistogram  %s\n",
      clip.clip_id(), clip.name(), clip.label(), clip.subject(), TagsText(clip.tags()),
      clip.frame_count(), clip.fps(), DurationText(clip.frame_count(), clip.fps()),
      clip.window_count(), clip.skeleton_id(),
      clip.has_created_at() ? google::protobuf::util::TimeUtil::ToString(clip.created_at()) : "",
      clip.codebook_version(), RunLengthText(response->symbols()), HistogramText(clip.histogram()));
  return kExitOk;
}

int RunList(CommandContext& context, const ParsedArgs& args) {
  if (!args.positionals().empty()) {
    return UsageError(context, absl::StrCat("unexpected argument \"", args.positionals()[0], "\""));
  }
  const absl::StatusOr<int64_t> limit = args.GetInt("limit", 100, 0, INT32_MAX);
  if (!limit.ok()) return UsageError(context, limit.status().message());
  absl::StatusOr<v1::ClipFilter> filter = ParseFilter(args);
  if (!filter.ok()) return UsageError(context, filter.status().message());

  // Pages through the listing until --limit clips (0: all) have been collected.
  std::vector<v1::ClipSummary> clips;
  v1::ListClipsRequest request;
  *request.mutable_filter() = *filter;
  request.set_page_token(args.Get("page-token"));
  std::string next_page_token;
  do {
    if (*limit > 0) {
      request.set_page_size(static_cast<uint32_t>(std::min<int64_t>(*limit - clips.size(), 1000)));
    }
    absl::StatusOr<v1::ListClipsResponse> page = context.client.ListClips(request);
    if (!page.ok()) return ReportError(context, "list", page.status());
    for (v1::ClipSummary& clip : *page->mutable_clips()) {
      if (*limit > 0 && static_cast<int64_t>(clips.size()) >= *limit) break;
      clips.push_back(std::move(clip));
    }
    next_page_token = page->next_page_token();
    request.set_page_token(next_page_token);
  } while (!next_page_token.empty() &&
           (*limit == 0 || static_cast<int64_t>(clips.size()) < *limit));

  if (context.json) {
    JsonWriter json;
    json.BeginObject().Key("clips").BeginArray();
    for (const v1::ClipSummary& clip : clips) {
      json.BeginObject();
      WriteClipMembersJson(json, clip);
      json.EndObject();
    }
    json.EndArray().Key("next_page_token").String(next_page_token).EndObject();
    context.out << json.text() << "\n";
    return kExitOk;
  }
  TablePrinter table({{"id", TablePrinter::Align::kRight},
                      {"name"},
                      {"label"},
                      {"subject"},
                      {"frames", TablePrinter::Align::kRight},
                      {"seconds", TablePrinter::Align::kRight},
                      {"windows", TablePrinter::Align::kRight}});
  for (const v1::ClipSummary& clip : clips) {
    table.AddRow({absl::StrCat(clip.clip_id()), clip.name(), clip.label(), clip.subject(),
                  absl::StrCat(clip.frame_count()),
                  absl::StrFormat("%.2f", clip.frame_count() / (clip.fps() > 0 ? clip.fps() : 120)),
                  absl::StrCat(clip.window_count())});
  }
  context.out << table.Render();
  if (!next_page_token.empty()) {
    context.out << "(more clips: add --page-token " << next_page_token << ")\n";
  }
  return kExitOk;
}

int RunDelete(CommandContext& context, const ParsedArgs& args) {
  absl::StatusOr<int64_t> id = ClipIdArgument(args);
  if (!id.ok()) return UsageError(context, id.status().message());
  const absl::Status status = context.client.DeleteClip(*id);
  if (!status.ok()) return ReportError(context, absl::StrCat("delete ", *id), status);
  if (context.json) {
    JsonWriter json;
    json.BeginObject().Key("id").Int(*id).Key("deleted").Bool(true).EndObject();
    context.out << json.text() << "\n";
  } else {
    context.out << "deleted clip " << *id << "\n";
  }
  return kExitOk;
}

const FlagSpec kTagFlag{"tag", '\0', "KEY=VALUE", "annotate the clip", /*repeated=*/true};

}  // namespace

Command UploadCommand() {
  return {.name = "upload",
          .brief = "upload one clip (ASF skeleton + AMC motion)",
          .usage = "upload --asf SKELETON.asf --amc CLIP.amc [options]",
          .summary =
              "Uploads one AMC clip with its ASF skeleton. Prints the clip's id, frame "
              "count and run-length symbol sequence (an identical clip already stored "
              "is returned, not stored twice).",
          .flags = {{"asf", '\0', "FILE", "ASF skeleton the clip was recorded with (required)"},
                    {"amc", '\0', "FILE", "AMC motion file (required)"},
                    {"name", '\0', "NAME", "clip name (default: the AMC file name)"},
                    {"label", '\0', "LABEL", "category label, e.g. walk"},
                    {"subject", '\0', "SUBJECT", "subject identifier"},
                    {"fps", '\0', "FPS", "frame rate of the AMC file (default 120)"},
                    kTagFlag},
          .default_deadline = absl::Seconds(120),
          .run = RunUpload};
}

Command GetCommand() {
  return {.name = "get",
          .brief = "show one stored clip",
          .usage = "get ID",
          .summary = "Shows one stored clip: metadata, symbol sequence and histogram.",
          .flags = {},
          .run = RunGet};
}

Command ListCommand() {
  return {.name = "list",
          .brief = "list stored clips",
          .usage = "list [--label L] [--subject S] [--tag K=V] [--limit N]",
          .summary = "Lists stored clips in increasing id order.",
          .flags = {{"label", '\0', "LABEL", "only clips with this label"},
                    {"subject", '\0', "SUBJECT", "only clips of this subject"},
                    {"tag", '\0', "KEY=VALUE", "only clips with this tag", /*repeated=*/true},
                    {"limit", '\0', "N", "list at most N clips, 0 for all (default 100)"},
                    {"page-token", '\0', "TOKEN", "continue a listing cut by --limit"}},
          .run = RunList};
}

Command DeleteCommand() {
  return {.name = "delete",
          .brief = "delete a stored clip",
          .usage = "delete ID",
          .summary = "Deletes a stored clip and everything derived from it.",
          .flags = {},
          .run = RunDelete};
}

}  // namespace motionq::cli
