#include "tools/clip_list.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace motionq::tools {
namespace {

// A list names files inside one folder: no path separators, no parent references.
bool IsPlainFileName(const std::string& name) {
  return !name.empty() && name.find('/') == std::string::npos &&
         name.find('\\') == std::string::npos && name != "." && name != "..";
}

}  // namespace

absl::StatusOr<std::vector<ListedClip>> ReadClipList(const std::string& path,
                                                     bool require_category) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot open clip list"));
  std::vector<ListedClip> clips;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    absl::string_view text = absl::StripSuffix(line, "\r");
    text = absl::StripAsciiWhitespace(text);
    if (text.empty() || text[0] == '#') continue;
    std::vector<std::string> fields = absl::StrSplit(text, '\t');
    for (std::string& field : fields) field = std::string(absl::StripAsciiWhitespace(field));
    ListedClip clip;
    if (fields.size() == 3) {
      clip = {fields[0], fields[1], fields[2]};
    } else if (fields.size() == 2 && !require_category) {
      clip = {fields[0], "", fields[1]};
    } else {
      return absl::InvalidArgumentError(absl::StrCat(
          path, ":", number, ": expected ",
          require_category ? "clip<TAB>category<TAB>skeleton" : "clip[<TAB>category]<TAB>skeleton",
          ", got ", fields.size(), " field(s)"));
    }
    if (!IsPlainFileName(clip.clip) || !IsPlainFileName(clip.skeleton) ||
        (require_category && clip.category.empty())) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ":", number,
                       ": clip and skeleton must be plain file names and the category "
                       "non-empty"));
    }
    clips.push_back(std::move(clip));
  }
  if (clips.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": lists no clip"));
  return clips;
}

absl::StatusOr<std::vector<ListedClip>> ListAmcFolder(const std::string& folder,
                                                      const std::string& fallback_skeleton) {
  namespace fs = std::filesystem;
  std::error_code error;
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
    if (entry.is_regular_file() && entry.path().extension() == ".amc") {
      names.push_back(entry.path().filename().string());
    }
  }
  if (error) return absl::NotFoundError(absl::StrCat(folder, ": ", error.message()));
  std::sort(names.begin(), names.end());
  std::vector<ListedClip> clips;
  for (const std::string& name : names) {
    std::string skeleton = name.substr(0, name.find('_')) + ".asf";
    if (name.find('_') == std::string::npos || !fs::exists(fs::path(folder) / skeleton)) {
      if (fallback_skeleton.empty()) {
        return absl::NotFoundError(absl::StrCat(folder, "/", name, ": no skeleton ", skeleton,
                                                " (give a fallback skeleton)"));
      }
      skeleton = fallback_skeleton;
    }
    clips.push_back({name, "", skeleton});
  }
  if (clips.empty()) return absl::NotFoundError(absl::StrCat(folder, ": no .amc file"));
  return clips;
}

}  // namespace motionq::tools
