// export, export-dir and backup: getting stored data back.
#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/time/clock.h"
#include "client/cli/command.h"
#include "client/cli/exit_code.h"
#include "client/cli/labels_file.h"
#include "client/cli/proto_text.h"
#include "util/file.h"

namespace motionq::cli {
namespace {

namespace fs = std::filesystem;

constexpr char kLabelsFileName[] = "labels.tsv";
constexpr std::size_t kMaxFileNameBytes = 200;

// "1 clip", "6 clips".
std::string Count(uint64_t n, absl::string_view noun) {
  return absl::StrCat(n, " ", noun, n == 1 ? "" : "s");
}

// --- export ------------------------------------------------------------------------------------

struct ExportFlags {
  int64_t id = 0;
  std::string out;
  std::string format;  // empty: as stored
};

int RunExport(CommandContext& context, const ExportFlags& flags) {
  v1::ClipFormat format = v1::CLIP_FORMAT_UNSPECIFIED;
  if (!flags.format.empty()) {
    absl::StatusOr<v1::ClipFormat> parsed = ParseClipFormat(flags.format);
    if (!parsed.ok()) return UsageError(context, parsed.status().message());
    format = *parsed;
  }
  absl::StatusOr<v1::ExportedClip> header = context.client.ExportClip(flags.id, format, flags.out);
  if (!header.ok()) return ReportError(context, absl::StrCat("export ", flags.id), header.status());
  if (context.json) {
    const Json json = {{"id", header->clip().clip_id()},
                       {"name", header->clip().name()},
                       {"file", flags.out},
                       {"format", ClipFormatText(header->format())},
                       {"bytes", header->size_bytes()},
                       {"sha256", header->sha256()}};
    context.out << JsonText(json) << "\n";
    return kExitOk;
  }
  context.out << absl::StrFormat("clip %d (%s) written to %s: %s %s, SHA-256 %s\n",
                                 header->clip().clip_id(), header->clip().name(), flags.out,
                                 absl::AsciiStrToUpper(ClipFormatText(header->format())),
                                 ByteSizeText(header->size_bytes()), header->sha256());
  return kExitOk;
}

// --- backup ------------------------------------------------------------------------------------

int RunBackup(CommandContext& context, const std::string& out) {
  const absl::Time start = absl::Now();
  absl::StatusOr<v1::BackupHeader> header = context.client.Backup(out);
  if (!header.ok()) return ReportError(context, "backup", header.status());
  const double seconds = absl::ToDoubleSeconds(absl::Now() - start);
  if (context.json) {
    const Json json = {{"file", out},
                       {"bytes", header->size_bytes()},
                       {"clips", header->clip_count()},
                       {"skeletons", header->skeleton_count()},
                       {"active_codebook_version", header->active_codebook_version()},
                       {"schema_version", header->schema_version()},
                       {"seconds", seconds}};
    context.out << JsonText(json) << "\n";
    return kExitOk;
  }
  context.out << absl::StrFormat(
      "backup written to %s in %.1f s: %s, %s, %s, codebook version %d\n"
      "restore: motionq-server --db %s\n",
      out, seconds, ByteSizeText(header->size_bytes()), Count(header->clip_count(), "clip"),
      Count(header->skeleton_count(), "skeleton"), header->active_codebook_version(), out);
  return kExitOk;
}

// --- export-dir --------------------------------------------------------------------------------

// Whether `name` can be a file name in the folder as it is (and a CLIP field of labels.tsv).
bool UsableFileName(absl::string_view name) {
  if (name.empty() || name.size() > kMaxFileNameBytes || name.front() == '.' ||
      name.front() == '#' || name == kLabelsFileName) {
    return false;
  }
  return std::none_of(name.begin(), name.end(), [](char c) {
    const auto byte = static_cast<unsigned char>(c);
    return c == '/' || byte < 0x20 || byte == 0x7f;
  });
}

// The clip's name when it is a usable file name with its format's extension (.amc, .bvh), else
// one made from it; unique in `taken`.
std::string FileNameFor(const v1::ClipSummary& clip, std::set<std::string>& taken) {
  const std::string extension = absl::StrCat(".", ClipFormatText(clip.format()));
  std::string name = clip.name();
  if (!UsableFileName(name)) name = absl::StrCat("clip-", clip.clip_id());
  if (!absl::EndsWithIgnoreCase(name, extension)) absl::StrAppend(&name, extension);
  if (taken.contains(name)) {
    name = absl::StrCat(name.substr(0, name.size() - extension.size()), "-", clip.clip_id(),
                        extension);
  }
  taken.insert(name);
  return name;
}

// Writes `text` to `path`, readable by its owner only, as the downloaded clips are.
absl::Status WritePrivateFile(const fs::path& path, absl::string_view text) {
  if (absl::Status written = WriteFile(path.string(), text); !written.ok()) return written;
  std::error_code error;
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write, error);
  if (error) {
    return absl::ErrnoToStatus(error.value(), absl::StrCat("cannot restrict ", path.string()));
  }
  return absl::OkStatus();
}

struct ExportDirFlags {
  std::string folder;
  FilterFlags filter;
};

struct Exported {
  v1::ClipSummary clip;
  std::string file;
  absl::Status status;
  uint64_t bytes = 0;
};

// Creates `folder` (mode 0700: what goes in is patient data) unless it exists and is empty.
absl::Status CheckEmptyOrAbsent(const fs::path& folder) {
  std::error_code error;
  if (!fs::exists(folder, error)) {
    fs::create_directories(folder, error);
    if (!error) fs::permissions(folder, fs::perms::owner_all, error);
    if (error) {
      return absl::ErrnoToStatus(error.value(), absl::StrCat("cannot create ", folder.string()));
    }
    return absl::OkStatus();
  }
  if (!fs::is_directory(folder, error)) {
    return absl::FailedPreconditionError(absl::StrCat(folder.string(), " is not a folder"));
  }
  if (!fs::is_empty(folder, error)) {
    return absl::FailedPreconditionError(
        absl::StrCat(folder.string(), " is not empty: export into a new or empty folder"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<v1::ClipSummary>> ListAll(client::Client& client,
                                                     const v1::ClipFilter& filter) {
  std::vector<v1::ClipSummary> clips;
  v1::ListClipsRequest request;
  request.set_page_size(1000);
  *request.mutable_filter() = filter;
  do {
    absl::StatusOr<v1::ListClipsResponse> page = client.ListClips(request);
    if (!page.ok()) return page.status();
    for (const v1::ClipSummary& clip : page->clips()) clips.push_back(clip);
    request.set_page_token(page->next_page_token());
  } while (!request.page_token().empty());
  return clips;
}

int RunExportDir(CommandContext& context, const ExportDirFlags& flags) {
  absl::StatusOr<v1::ClipFilter> filter = ParseFilter(flags.filter);
  if (!filter.ok()) return UsageError(context, filter.status().message());
  const fs::path folder = flags.folder;
  if (absl::Status status = CheckEmptyOrAbsent(folder); !status.ok()) {
    return ReportError(context, "export-dir", status);
  }
  const absl::Time start = absl::Now();
  absl::StatusOr<std::vector<v1::ClipSummary>> clips = ListAll(context.client, *filter);
  if (!clips.ok()) return ReportError(context, "export-dir", clips.status());

  std::ostream& progress = context.json ? context.err : context.out;
  std::set<std::string> taken;
  std::map<int64_t, absl::Status> skeletons;  // by id: written to skeleton-ID.asf, or why not
  std::vector<Exported> outcomes;
  std::string labels = absl::StrCat(
      "# motionq export-dir of ", context.server_address, ": clips, skeletons and this file;\n",
      "# re-import with: motionq upload-dir DIR --labels DIR/", kLabelsFileName, "\n",
      "# CLIP\tLABEL\tSKELETON\tFPS\tSUBJECT\tKEY=VALUE...\n");
  absl::Status stop_status;
  for (const v1::ClipSummary& clip : *clips) {
    Exported& outcome = outcomes.emplace_back();
    outcome.clip = clip;
    outcome.file = FileNameFor(clip, taken);
    // A BVH file holds its skeleton and frame rate.
    const bool bvh = clip.format() == v1::CLIP_FORMAT_BVH;
    const std::string skeleton_file =
        bvh ? "" : absl::StrCat("skeleton-", clip.skeleton_id(), ".asf");
    LabelEntry entry{clip.label(), skeleton_file, clip.fps(), clip.subject(), {}};
    for (const v1::Tag& tag : clip.tags()) entry.tags.emplace_back(tag.key(), tag.value());
    absl::StatusOr<std::string> line = FormatLabelsLine(outcome.file, entry);
    if (!line.ok()) {
      outcome.status = line.status();
    } else if (!bvh) {
      auto [skeleton, first] = skeletons.try_emplace(clip.skeleton_id());
      if (first) {
        absl::StatusOr<v1::GetSkeletonResponse> asf =
            context.client.GetSkeleton(clip.skeleton_id());
        skeleton->second =
            asf.ok() ? WritePrivateFile(folder / skeleton_file, asf->asf_text()) : asf.status();
      }
      outcome.status = skeleton->second;
    }
    if (outcome.status.ok()) {
      absl::StatusOr<v1::ExportedClip> header = context.client.ExportClip(
          clip.clip_id(), v1::CLIP_FORMAT_UNSPECIFIED, (folder / outcome.file).string());
      if (header.ok()) {
        outcome.bytes = header->size_bytes();
        labels += *line;
      } else {
        outcome.status = header.status();
      }
    }
    const std::string counter = absl::StrFormat("[%d/%d]", outcomes.size(), clips->size());
    if (outcome.status.ok()) {
      progress << absl::StrFormat("%s ok %s: clip %d, %s\n", counter, outcome.file, clip.clip_id(),
                                  ByteSizeText(outcome.bytes));
    } else {
      progress << absl::StrFormat("%s FAILED clip %d (%s): %s: %s\n", counter, clip.clip_id(),
                                  clip.name(), absl::StatusCodeToString(outcome.status.code()),
                                  outcome.status.message());
      if (StopsBatch(outcome.status)) {
        stop_status = outcome.status;
        break;
      }
    }
  }
  if (absl::Status written = WritePrivateFile(folder / kLabelsFileName, labels); !written.ok()) {
    return ReportError(context, "export-dir", written);
  }

  const auto skeleton_files = static_cast<uint64_t>(
      std::count_if(skeletons.begin(), skeletons.end(),
                    [](const auto& skeleton) { return skeleton.second.ok(); }));
  int exported = 0;
  uint64_t bytes = 0;
  std::vector<std::string> failed, renamed;
  for (const Exported& outcome : outcomes) {
    if (!outcome.status.ok()) {
      failed.push_back(absl::StrCat(outcome.clip.clip_id()));
      continue;
    }
    ++exported;
    bytes += outcome.bytes;
    if (outcome.file != outcome.clip.name()) {
      renamed.push_back(absl::StrFormat("%d (\"%s\") as %s", outcome.clip.clip_id(),
                                        outcome.clip.name(), outcome.file));
    }
  }
  const double seconds = absl::ToDoubleSeconds(absl::Now() - start);
  if (context.json) {
    Json exported_json = Json::array();
    Json failed_json = Json::array();
    for (const Exported& outcome : outcomes) {
      if (outcome.status.ok()) {
        exported_json.push_back({{"id", outcome.clip.clip_id()},
                                 {"name", outcome.clip.name()},
                                 {"file", outcome.file},
                                 {"bytes", outcome.bytes}});
      } else {
        failed_json.push_back({{"id", outcome.clip.clip_id()},
                               {"name", outcome.clip.name()},
                               {"code", absl::StatusCodeToString(outcome.status.code())},
                               {"message", std::string(outcome.status.message())}});
      }
    }
    const Json json = {{"folder", folder.string()},
                       {"clips", clips->size()},
                       {"exported", std::move(exported_json)},
                       {"failed", std::move(failed_json)},
                       {"skeletons", skeleton_files},
                       {"bytes", bytes},
                       {"seconds", seconds},
                       {"stopped", !stop_status.ok()}};
    context.out << JsonText(json) << "\n";
  } else {
    context.out << absl::StrFormat("exported %d of %s to %s in %.1f s: %s, %s", exported,
                                   Count(clips->size(), "clip"), folder.string(), seconds,
                                   ByteSizeText(bytes), Count(skeleton_files, "skeleton file"));
    if (!renamed.empty()) {
      context.out << absl::StrFormat("; %d under another file name: %s", renamed.size(),
                                     absl::StrJoin(renamed, ", "));
    }
    if (!failed.empty()) {
      context.out << absl::StrFormat("; %d failed: clips %s", failed.size(),
                                     absl::StrJoin(failed, ", "));
    }
    context.out << "\n";
  }
  if (!stop_status.ok()) {
    context.err << "motionq: export-dir stopped after " << outcomes.size() << " of "
                << clips->size() << " clips: " << absl::StatusCodeToString(stop_status.code())
                << ": " << stop_status.message() << "\n";
    return ExitCodeFor(stop_status);
  }
  return failed.empty() ? kExitOk : kExitPartialFailure;
}

}  // namespace

Command ExportCommand() {
  return {.name = "export",
          .brief = "write a stored clip's file, as uploaded or converted to BVH",
          .usage = "export ID --out FILE [--format amc|bvh]",
          .summary =
              "Writes stored clip ID to FILE, byte for byte as it was uploaded, or with "
              "--format bvh an AMC clip converted to BVH (same joint positions). The file is "
              "replaced only once every byte has arrived and its size and SHA-256 match the "
              "server's; on any failure FILE is left as it was.",
          .default_deadline = absl::Seconds(120),
          .declare = [](CLI::App& app) -> CommandRunner {
            auto flags = std::make_shared<ExportFlags>();
            AddInteger(app, "ID", &flags->id, 1, INT64_MAX, "ID", "the clip's id")->required();
            AddText(app, "--out", &flags->out, "FILE", "file to write")->required();
            AddText(app, "--format", &flags->format, "FORMAT", "amc or bvh (default: as uploaded)");
            return [flags](CommandContext& context) { return RunExport(context, *flags); };
          }};
}

Command ExportDirCommand() {
  return {.name = "export-dir",
          .brief = "write every stored clip, its skeleton and a labels file to a folder",
          .usage = "export-dir DIR [--label L] [--subject S] [--tag K=V]",
          .summary =
              "Writes every stored clip (or those matching the filter) to DIR as it was "
              "uploaded, each skeleton as skeleton-ID.asf, and labels.tsv with every clip's "
              "label, skeleton, frame rate, subject and tags, so that 'motionq upload-dir DIR "
              "--labels DIR/labels.tsv' stores them again elsewhere. A clip keeps its name as "
              "its file name when that is a usable .amc file name (else clip-ID.amc, and a "
              "second clip of one name gets -ID); the summary lists such clips. DIR must be "
              "empty or absent. A clip that fails is reported and skipped; the exit code is 1 "
              "if any failed.",
          .default_deadline = absl::Seconds(120),
          .declare = [](CLI::App& app) -> CommandRunner {
            auto flags = std::make_shared<ExportDirFlags>();
            AddPositional(app, "DIR", &flags->folder, "the folder to write")->required();
            AddFilterFlags(app, &flags->filter, "only clips");
            return [flags](CommandContext& context) { return RunExportDir(context, *flags); };
          }};
}

Command BackupCommand() {
  return {.name = "backup",
          .brief = "copy the whole database while the server keeps serving",
          .usage = "backup --out FILE.db",
          .summary =
              "Writes a consistent copy of the server's database to FILE.db while it keeps "
              "serving: every change committed before the backup began, nothing after. The "
              "file is replaced only once the copy is complete and its size and SHA-256 match "
              "the server's. Restore by starting motionq-server with --db FILE.db. Needs a "
              "write token when the server has tokens.",
          .default_deadline = absl::Hours(1),
          .declare = [](CLI::App& app) -> CommandRunner {
            auto out = std::make_shared<std::string>();
            AddText(app, "--out", out.get(), "FILE.db", "file to write")->required();
            return [out](CommandContext& context) { return RunBackup(context, *out); };
          }};
}

}  // namespace motionq::cli
