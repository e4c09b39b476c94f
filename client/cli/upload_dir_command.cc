// upload-dir: every AMC and BVH file of a folder, with a progress bar and a summary.
#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <system_error>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "client/cli/command.h"
#include "client/cli/exit_code.h"
#include "client/cli/labels_file.h"
#include "client/cli/proto_text.h"
#include "client/progress_bar.h"
#include "util/file.h"

namespace motionq::cli {
namespace {

namespace fs = std::filesystem;

struct ClipFile {
  fs::path path;
  uint64_t bytes = 0;
  bool bvh = false;
};

absl::StatusOr<std::vector<ClipFile>> ListClipFiles(const fs::path& folder) {
  std::error_code error;
  fs::directory_iterator it(folder, error);
  if (error) {
    return absl::ErrnoToStatus(error.value(), absl::StrCat("cannot list ", folder.string()));
  }
  std::vector<ClipFile> files;
  for (const fs::directory_entry& entry : it) {
    if (!entry.is_regular_file(error)) continue;
    const std::string extension = absl::AsciiStrToLower(entry.path().extension().string());
    if (extension != ".amc" && extension != ".bvh") continue;
    files.push_back({entry.path(), entry.file_size(error), extension == ".bvh"});
  }
  std::sort(files.begin(), files.end(),
            [](const ClipFile& a, const ClipFile& b) { return a.path < b.path; });
  return files;
}

// CMU names clips SUBJECT_TRIAL.amc; the subject is the part before the first '_'.
std::string SubjectOf(const fs::path& clip) {
  const std::string stem = clip.stem().string();
  const auto underscore = stem.find('_');
  return underscore == std::string::npos ? "" : stem.substr(0, underscore);
}

struct Outcome {
  std::string file;
  absl::Status status;
  v1::UploadClipResponse response;
  std::string label;
};

struct UploadDirFlags {
  std::string folder;
  std::string labels;
  std::string asf;
  double fps = 120;
  std::vector<std::string> tags;
};

int RunUploadDir(CommandContext& context, const UploadDirFlags& flags) {
  absl::StatusOr<std::vector<v1::Tag>> tags = ParseTags(flags.tags);
  if (!tags.ok()) return UsageError(context, tags.status().message());
  const fs::path folder = flags.folder;

  std::map<std::string, LabelEntry> labels;
  if (!flags.labels.empty()) {
    absl::StatusOr<std::map<std::string, LabelEntry>> read = ReadLabelsFile(flags.labels);
    if (!read.ok()) return ReportError(context, "upload-dir", read.status());
    labels = *std::move(read);
  }
  absl::StatusOr<std::vector<ClipFile>> files = ListClipFiles(folder);
  if (!files.ok()) return ReportError(context, "upload-dir", files.status());
  uint64_t total_bytes = 0;
  for (const ClipFile& file : *files) total_bytes += file.bytes;

  // ASF texts by path, read once per skeleton.
  std::map<std::string, absl::StatusOr<std::string>> skeletons;
  auto skeleton_text = [&](const std::string& path) -> const absl::StatusOr<std::string>& {
    auto it = skeletons.find(path);
    if (it == skeletons.end()) it = skeletons.emplace(path, ReadFile(path)).first;
    return it->second;
  };

  std::ostream& progress_out = context.json ? context.err : context.out;
  client::ProgressBar progress(progress_out, context.interactive && !context.json,
                               static_cast<int>(files->size()), total_bytes);
  std::vector<Outcome> outcomes;
  absl::Status stop_status;
  for (const ClipFile& file : *files) {
    Outcome& outcome = outcomes.emplace_back();
    outcome.file = file.path.filename().string();
    const auto label_it = labels.find(outcome.file);
    std::string skeleton_path;
    if (file.bvh) {
      // The file holds its skeleton.
    } else if (!flags.asf.empty()) {
      skeleton_path = flags.asf;
    } else if (label_it != labels.end() && !label_it->second.skeleton.empty()) {
      skeleton_path = (folder / label_it->second.skeleton).string();
    } else {
      skeleton_path = (folder / (SubjectOf(file.path) + ".asf")).string();
    }
    const absl::StatusOr<std::string>* asf = file.bvh ? nullptr : &skeleton_text(skeleton_path);
    if (asf != nullptr && !asf->ok()) {
      outcome.status = absl::Status(
          asf->status().code(), absl::StrCat("no skeleton: ", asf->status().message(),
                                             " (give --asf, or a SKELETON column in --labels)"));
    } else {
      const LabelEntry* entry = label_it != labels.end() ? &label_it->second : nullptr;
      v1::ClipMetadata metadata;
      metadata.set_name(outcome.file);
      if (file.bvh) {
        metadata.set_format(v1::CLIP_FORMAT_BVH);
      } else {
        metadata.set_asf_text(**asf);
        metadata.set_fps(entry && entry->fps ? *entry->fps : flags.fps);
      }
      if (entry) outcome.label = entry->label;
      metadata.set_label(outcome.label);
      metadata.set_subject(entry && entry->subject ? *entry->subject : SubjectOf(file.path));
      // --tag annotates every clip; a clip's own tag of the same key replaces it.
      std::map<std::string, std::string> clip_tags;
      for (const v1::Tag& tag : *tags) clip_tags[tag.key()] = tag.value();
      if (entry) {
        for (const auto& [key, value] : entry->tags) clip_tags[key] = value;
      }
      for (const auto& [key, value] : clip_tags) {
        v1::Tag* tag = metadata.add_tags();
        tag->set_key(key);
        tag->set_value(value);
      }
      absl::StatusOr<v1::UploadClipResponse> response =
          context.client.UploadClip(metadata, file.path.string());
      if (response.ok()) {
        outcome.response = *std::move(response);
      } else {
        outcome.status = response.status();
      }
    }
    if (outcome.status.ok()) {
      progress.Advance(outcome.response.frame_count(), file.bytes,
                       absl::StrFormat("ok %s: id %d, %d frames%s", outcome.file,
                                       outcome.response.clip_id(), outcome.response.frame_count(),
                                       outcome.response.created() ? "" : " (already stored)"),
                       /*important=*/false);
    } else {
      progress.Advance(0, file.bytes,
                       absl::StrFormat("FAILED %s: %s: %s", outcome.file,
                                       absl::StatusCodeToString(outcome.status.code()),
                                       outcome.status.message()),
                       /*important=*/true);
      if (StopsBatch(outcome.status)) {
        stop_status = outcome.status;
        break;
      }
    }
  }
  progress.Finish();

  int uploaded = 0, created = 0;
  std::vector<std::string> failed;
  for (const Outcome& outcome : outcomes) {
    if (outcome.status.ok()) {
      ++uploaded;
      if (outcome.response.created()) ++created;
    } else {
      failed.push_back(outcome.file);
    }
  }
  const double seconds = absl::ToDoubleSeconds(progress.elapsed());
  if (context.json) {
    Json uploaded_json = Json::array();
    Json failed_json = Json::array();
    for (const Outcome& outcome : outcomes) {
      if (outcome.status.ok()) {
        uploaded_json.push_back({{"file", outcome.file},
                                 {"id", outcome.response.clip_id()},
                                 {"label", outcome.label},
                                 {"frames", outcome.response.frame_count()},
                                 {"created", outcome.response.created()}});
      } else {
        failed_json.push_back({{"file", outcome.file},
                               {"code", absl::StatusCodeToString(outcome.status.code())},
                               {"message", std::string(outcome.status.message())}});
      }
    }
    const Json json = {{"files", files->size()},
                       {"uploaded", std::move(uploaded_json)},
                       {"failed", std::move(failed_json)},
                       {"frames", progress.done_frames()},
                       {"seconds", seconds},
                       {"stopped", !stop_status.ok()}};
    context.out << JsonText(json) << "\n";
  } else {
    context.out << absl::StrFormat(
        "uploaded %d of %d clips (%d new, %d already stored), %d frames in %.1f s", uploaded,
        files->size(), created, uploaded - created, progress.done_frames(), seconds);
    if (!failed.empty()) {
      context.out << absl::StrFormat("; %d failed: %s", failed.size(), absl::StrJoin(failed, ", "));
    }
    context.out << "\n";
  }
  if (!stop_status.ok()) {
    context.err << "motionq: upload-dir stopped after " << outcomes.size() << " of "
                << files->size() << " files: " << absl::StatusCodeToString(stop_status.code())
                << ": " << stop_status.message() << "\n";
    if (absl::IsUnavailable(stop_status)) {
      context.err << "motionq: is motionq-server running at " << context.server_address
                  << "? Set --server HOST:PORT or MOTIONQ_SERVER.\n";
    }
    return ExitCodeFor(stop_status);
  }
  return failed.empty() ? kExitOk : kExitPartialFailure;
}

}  // namespace

Command UploadDirCommand() {
  return {.name = "upload-dir",
          .brief = "upload every .amc and .bvh file of a folder",
          .usage = "upload-dir DIR [--labels FILE.tsv] [--asf SKELETON.asf] [options]",
          .summary =
              "Uploads every .amc and .bvh file in DIR (not its subfolders), in name order. A BVH "
              "file holds its skeleton and frame rate; the skeleton of "
              "NN_TT.amc is --asf if given, else the SKELETON column of --labels, else NN.asf in "
              "DIR; the subject is the SUBJECT column of --labels, else NN. A file that fails is "
              "reported and skipped; the exit code is 1 if any failed. Shows a progress bar on a "
              "terminal and one line per file otherwise. A folder written by export-dir uploads "
              "with --labels DIR/labels.tsv.",
          .default_deadline = absl::Seconds(120),
          .declare = [](CLI::App& app) -> CommandRunner {
            auto flags = std::make_shared<UploadDirFlags>();
            AddPositional(app, "DIR", &flags->folder, "the folder")->required();
            AddText(app, "--labels", &flags->labels, "FILE.tsv",
                    "labels: lines CLIP<TAB>LABEL[<TAB>SKELETON[<TAB>FPS[<TAB>SUBJECT"
                    "[<TAB>KEY=VALUE]...]]], '#' starts a comment");
            AddText(app, "--asf", &flags->asf, "FILE", "skeleton for every clip");
            AddNumber(app, "--fps", &flags->fps, 1, 10000, "FPS",
                      "frame rate of the AMC files (unless --labels gives one)");
            AddTexts(app, "--tag", &flags->tags, "KEY=VALUE", "annotate every clip");
            return [flags](CommandContext& context) { return RunUploadDir(context, *flags); };
          }};
}

}  // namespace motionq::cli
