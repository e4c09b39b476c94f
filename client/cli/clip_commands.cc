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
#include "client/table_printer.h"
#include "util/file.h"

namespace motionq::cli {
namespace {

using client::TablePrinter;

std::string TagsText(const google::protobuf::RepeatedPtrField<v1::Tag>& tags) {
  if (tags.empty()) return "(none)";
  return absl::StrJoin(tags, " ", [](std::string* out, const v1::Tag& tag) {
    absl::StrAppend(out, tag.key(), "=", tag.value());
  });
}

struct UploadFlags {
  std::string asf;
  std::string amc;
  std::string bvh;
  std::string name;
  std::string label;
  std::string subject;
  double fps = 120;
  std::vector<std::string> tags;
};

int RunUpload(CommandContext& context, const UploadFlags& flags) {
  absl::StatusOr<std::vector<v1::Tag>> tags = ParseTags(flags.tags);
  if (!tags.ok()) return UsageError(context, tags.status().message());

  const bool bvh = !flags.bvh.empty();
  if (!bvh && (flags.asf.empty() || flags.amc.empty())) {
    return UsageError(context, "give --bvh FILE, or both --asf and --amc");
  }
  const std::string& clip_path = bvh ? flags.bvh : flags.amc;
  v1::ClipMetadata metadata;
  metadata.set_name(flags.name.empty() ? std::filesystem::path(clip_path).filename().string()
                                       : flags.name);
  if (bvh) {
    metadata.set_format(v1::CLIP_FORMAT_BVH);
  } else {
    absl::StatusOr<std::string> asf_text = ReadFile(flags.asf);
    if (!asf_text.ok()) return ReportError(context, "upload", asf_text.status());
    metadata.set_asf_text(*std::move(asf_text));
    metadata.set_fps(flags.fps);
  }
  metadata.set_label(flags.label);
  metadata.set_subject(flags.subject);
  for (v1::Tag& tag : *tags) *metadata.add_tags() = std::move(tag);

  absl::StatusOr<v1::UploadClipResponse> response = context.client.UploadClip(metadata, clip_path);
  if (!response.ok())
    return ReportError(context, absl::StrCat("upload ", clip_path), response.status());
  uint64_t windows = 0;
  for (const v1::SymbolRun& run : response->symbols()) windows += run.length();
  if (context.json) {
    const Json json = {{"id", response->clip_id()},
                       {"created", response->created()},
                       {"name", metadata.name()},
                       {"label", metadata.label()},
                       {"subject", metadata.subject()},
                       {"format", bvh ? "bvh" : "amc"},
                       {"frames", response->frame_count()},
                       {"fps", response->fps()},
                       {"windows", windows},
                       {"skeleton_id", response->skeleton_id()},
                       {"codebook_version", response->codebook_version()},
                       {"histogram", HistogramJson(response->histogram())},
                       {"symbols", SymbolsJson(response->symbols())}};
    context.out << JsonText(json) << "\n";
    return kExitOk;
  }
  context.out << absl::StrFormat(
      "id         %d (%s)\nname       %s\nframes     %d (%s)\nwindows    %d\n"
      "skeleton   %d\ncodebook   %d\nsymbols    %s\nhistogram  %s\n",
      response->clip_id(), response->created() ? "new" : "already stored", metadata.name(),
      response->frame_count(), DurationText(response->frame_count(), response->fps()), windows,
      response->skeleton_id(), response->codebook_version(), RunLengthText(response->symbols()),
      HistogramText(response->histogram()));
  return kExitOk;
}

int RunGet(CommandContext& context, int64_t id) {
  absl::StatusOr<v1::GetClipResponse> response = context.client.GetClip(id);
  if (!response.ok()) return ReportError(context, absl::StrCat("get ", id), response.status());
  const v1::ClipSummary& clip = response->clip();
  if (context.json) {
    Json json = ClipJson(clip);
    json["symbols"] = SymbolsJson(response->symbols());
    context.out << JsonText(json) << "\n";
    return kExitOk;
  }
  context.out << absl::StrFormat(
      "id         %d\nname       %s\nformat     %s\nlabel      %s\nsubject    %s\n"
      "tags       %s\nframes     %d at %g fps (%s)\nwindows    %d\nskeleton   %d\n"
      "created    %s\ncodebook   %d\nsymbols    %s\nhistogram  %s\n",
      clip.clip_id(), clip.name(), ClipFormatText(clip.format()), clip.label(), clip.subject(),
      TagsText(clip.tags()), clip.frame_count(), clip.fps(),
      DurationText(clip.frame_count(), clip.fps()), clip.window_count(), clip.skeleton_id(),
      clip.has_created_at() ? google::protobuf::util::TimeUtil::ToString(clip.created_at()) : "",
      clip.codebook_version(), RunLengthText(response->symbols()), HistogramText(clip.histogram()));
  return kExitOk;
}

struct ListFlags {
  FilterFlags filter;
  int64_t limit = 100;
  std::string page_token;
};

int RunList(CommandContext& context, const ListFlags& flags) {
  const int64_t limit = flags.limit;
  absl::StatusOr<v1::ClipFilter> filter = ParseFilter(flags.filter);
  if (!filter.ok()) return UsageError(context, filter.status().message());

  // Pages through the listing until --limit clips (0: all) have been collected.
  std::vector<v1::ClipSummary> clips;
  v1::ListClipsRequest request;
  *request.mutable_filter() = *filter;
  request.set_page_token(flags.page_token);
  std::string next_page_token;
  do {
    if (limit > 0) {
      request.set_page_size(static_cast<uint32_t>(std::min<int64_t>(limit - clips.size(), 1000)));
    }
    absl::StatusOr<v1::ListClipsResponse> page = context.client.ListClips(request);
    if (!page.ok()) return ReportError(context, "list", page.status());
    for (v1::ClipSummary& clip : *page->mutable_clips()) {
      if (limit > 0 && static_cast<int64_t>(clips.size()) >= limit) break;
      clips.push_back(std::move(clip));
    }
    next_page_token = page->next_page_token();
    request.set_page_token(next_page_token);
  } while (!next_page_token.empty() && (limit == 0 || static_cast<int64_t>(clips.size()) < limit));

  if (context.json) {
    Json listed = Json::array();
    for (const v1::ClipSummary& clip : clips) listed.push_back(ClipJson(clip));
    context.out << JsonText({{"clips", std::move(listed)}, {"next_page_token", next_page_token}})
                << "\n";
    return kExitOk;
  }
  TablePrinter table({{"id", TablePrinter::Align::kRight},
                      {"name"},
                      {"format"},
                      {"label"},
                      {"subject"},
                      {"frames", TablePrinter::Align::kRight},
                      {"seconds", TablePrinter::Align::kRight},
                      {"windows", TablePrinter::Align::kRight}});
  for (const v1::ClipSummary& clip : clips) {
    table.AddRow({absl::StrCat(clip.clip_id()), clip.name(),
                  std::string(ClipFormatText(clip.format())), clip.label(), clip.subject(),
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

int RunDelete(CommandContext& context, int64_t id) {
  const absl::Status status = context.client.DeleteClip(id);
  if (!status.ok()) return ReportError(context, absl::StrCat("delete ", id), status);
  if (context.json) {
    context.out << JsonText({{"id", id}, {"deleted", true}}) << "\n";
  } else {
    context.out << "deleted clip " << id << "\n";
  }
  return kExitOk;
}

// A command whose one argument is a clip id.
CommandRunner DeclareClipIdCommand(CLI::App& app, int (*run)(CommandContext&, int64_t)) {
  auto id = std::make_shared<int64_t>(0);
  AddInteger(app, "ID", id.get(), 1, INT64_MAX, "ID", "the clip's id")->required();
  return [id, run](CommandContext& context) { return run(context, *id); };
}

}  // namespace

Command UploadCommand() {
  return {.name = "upload",
          .brief = "upload one clip (ASF skeleton + AMC motion, or a BVH file)",
          .usage = "upload (--asf SKELETON.asf --amc CLIP.amc | --bvh CLIP.bvh) [options]",
          .summary =
              "Uploads one AMC clip with its ASF skeleton, or one BVH file (skeleton and frame "
              "rate included). Prints the clip's id, frame count and run-length symbol "
              "sequence (an identical clip already stored is returned, not stored twice).",
          .default_deadline = absl::Seconds(120),
          .declare = [](CLI::App& app) -> CommandRunner {
            auto flags = std::make_shared<UploadFlags>();
            CLI::Option* asf = AddText(app, "--asf", &flags->asf, "FILE",
                                       "ASF skeleton the clip was recorded with");
            CLI::Option* amc = AddText(app, "--amc", &flags->amc, "FILE", "AMC motion file");
            CLI::Option* bvh = AddText(app, "--bvh", &flags->bvh, "FILE", "BVH motion file");
            AddText(app, "--name", &flags->name, "NAME", "clip name (default: the file name)");
            AddText(app, "--label", &flags->label, "LABEL", "category label, e.g. walk");
            AddText(app, "--subject", &flags->subject, "SUBJECT", "subject identifier");
            CLI::Option* fps =
                AddNumber(app, "--fps", &flags->fps, 1, 10000, "FPS", "frame rate of the AMC file");
            bvh->excludes(asf)->excludes(amc)->excludes(fps);
            AddTexts(app, "--tag", &flags->tags, "KEY=VALUE", "annotate the clip");
            return [flags](CommandContext& context) { return RunUpload(context, *flags); };
          }};
}

Command GetCommand() {
  return {.name = "get",
          .brief = "show one stored clip",
          .usage = "get ID",
          .summary = "Shows one stored clip: metadata, symbol sequence and histogram.",
          .declare = [](CLI::App& app) { return DeclareClipIdCommand(app, RunGet); }};
}

Command ListCommand() {
  return {.name = "list",
          .brief = "list stored clips",
          .usage = "list [--label L] [--subject S] [--tag K=V] [--limit N]",
          .summary = "Lists stored clips in increasing id order.",
          .declare = [](CLI::App& app) -> CommandRunner {
            auto flags = std::make_shared<ListFlags>();
            AddFilterFlags(app, &flags->filter, "only clips");
            AddInteger(app, "--limit", &flags->limit, 0, INT32_MAX, "N",
                       "list at most N clips, 0 for all");
            AddText(app, "--page-token", &flags->page_token, "TOKEN",
                    "continue a listing cut by --limit");
            return [flags](CommandContext& context) { return RunList(context, *flags); };
          }};
}

Command DeleteCommand() {
  return {.name = "delete",
          .brief = "delete a stored clip",
          .usage = "delete ID",
          .summary = "Deletes a stored clip and everything derived from it.",
          .declare = [](CLI::App& app) { return DeclareClipIdCommand(app, RunDelete); }};
}

}  // namespace motionq::cli
