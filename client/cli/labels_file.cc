#include "client/cli/labels_file.h"

#include <charconv>
#include <cmath>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "util/file.h"

namespace motionq::cli {
namespace {

// Frame rates the server accepts.
constexpr double kMaxFps = 10000;

enum Field { kClip, kLabel, kSkeleton, kFps, kSubject, kFirstTag };

absl::Status Unwritable(const std::string& clip, absl::string_view what) {
  return absl::InvalidArgumentError(
      absl::StrCat("clip ", clip, ": ", what, " cannot be written to a labels file"));
}

bool HoldsSeparator(absl::string_view text) {
  return text.find_first_of("\t\r\n") != absl::string_view::npos;
}

}  // namespace

absl::StatusOr<std::map<std::string, LabelEntry>> ReadLabelsFile(const std::string& path) {
  absl::StatusOr<std::string> text = ReadFile(path);
  if (!text.ok()) return text.status();
  std::map<std::string, LabelEntry> labels;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(*text, '\n')) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (absl::StripAsciiWhitespace(line).empty() || line.front() == '#') continue;
    const auto error = [&](absl::string_view message) {
      return absl::InvalidArgumentError(absl::StrFormat("%s:%d: %s", path, line_number, message));
    };
    std::vector<std::string> fields = absl::StrSplit(line, '\t');
    if (fields.size() < 2 || fields[kClip].empty()) {
      return error(absl::StrFormat(
          "expected CLIP<TAB>LABEL[<TAB>SKELETON[<TAB>FPS[<TAB>SUBJECT[<TAB>KEY=VALUE]...]]], "
          "got %d tab-separated field%s",
          fields.size(), fields.size() == 1 ? "" : "s"));
    }
    LabelEntry entry;
    entry.label = fields[kLabel];
    if (fields.size() > kSkeleton) entry.skeleton = fields[kSkeleton];
    if (fields.size() > kFps && !fields[kFps].empty()) {
      double fps = 0;
      if (!absl::SimpleAtod(fields[kFps], &fps) || !std::isfinite(fps) || fps <= 0 ||
          fps > kMaxFps) {
        return error(
            absl::StrFormat("FPS: expected a frame rate above 0 and at most %g, got \"%s\"",
                            kMaxFps, fields[kFps]));
      }
      entry.fps = fps;
    }
    if (fields.size() > kSubject) entry.subject = fields[kSubject];
    for (std::size_t i = kFirstTag; i < fields.size(); ++i) {
      const auto equals = fields[i].find('=');
      if (equals == std::string::npos || equals == 0) {
        return error(
            absl::StrFormat("field %d: expected a tag KEY=VALUE, got \"%s\"", i + 1, fields[i]));
      }
      entry.tags.emplace_back(fields[i].substr(0, equals), fields[i].substr(equals + 1));
    }
    if (!labels.emplace(fields[kClip], std::move(entry)).second) {
      return error(absl::StrFormat("clip %s is listed twice", fields[kClip]));
    }
  }
  return labels;
}

absl::StatusOr<std::string> FormatLabelsLine(const std::string& clip, const LabelEntry& entry) {
  if (clip.empty() || HoldsSeparator(clip) || clip.front() == '#') {
    return Unwritable(clip, "its file name");
  }
  if (HoldsSeparator(entry.label)) return Unwritable(clip, "its label");
  if (HoldsSeparator(entry.skeleton)) return Unwritable(clip, "its skeleton file name");
  if (entry.subject && HoldsSeparator(*entry.subject)) return Unwritable(clip, "its subject");
  std::string line = absl::StrCat(clip, "\t", entry.label, "\t", entry.skeleton, "\t");
  if (entry.fps) {
    char fps[32];
    const auto end = std::to_chars(fps, fps + sizeof(fps), *entry.fps).ptr;
    line.append(fps, end);
  }
  if (entry.subject || !entry.tags.empty()) {
    absl::StrAppend(&line, "\t", entry.subject.value_or(""));
  }
  for (const auto& [key, value] : entry.tags) {
    if (key.empty() || key.find('=') != std::string::npos || HoldsSeparator(key) ||
        HoldsSeparator(value)) {
      return Unwritable(clip, absl::StrCat("its tag \"", key, "\""));
    }
    absl::StrAppend(&line, "\t", key, "=", value);
  }
  absl::StrAppend(&line, "\n");
  return line;
}

}  // namespace motionq::cli
