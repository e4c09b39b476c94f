#include "core/rig_mapping.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <utility>

#include "absl/status/status.h"
#include "core/internal/text_scanner.h"

namespace motionq {
namespace {

using internal::Quote;
using internal::StrCat;

constexpr int kMaxNamesListed = 12;

bool IsUpper(char c) { return c >= 'A' && c <= 'Z'; }
bool IsLower(char c) { return c >= 'a' && c <= 'z'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsSeparator(char c) { return c == ' ' || c == '\t' || c == '_' || c == '-' || c == '.'; }

// Lower-case words of a joint name (see the header): "mixamorig:LeftUpLeg" -> left, up, leg;
// "Bip01 L Thigh" -> l, thigh; "LUArm" -> lu, arm; "thigh_l" -> thigh, l.
std::vector<std::string> WordsOf(std::string_view name) {
  if (std::size_t cut = name.find_last_of(":|"); cut != std::string_view::npos) {
    name.remove_prefix(cut + 1);
  }
  std::vector<std::string> words;
  std::string word;
  const auto flush = [&] {
    if (!word.empty()) words.push_back(internal::AsciiLower(word));
    word.clear();
  };
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (IsSeparator(c)) {
      flush();
      continue;
    }
    if (!word.empty()) {
      const char previous = word.back();
      const bool next_lower = i + 1 < name.size() && IsLower(name[i + 1]);
      const bool camel = IsUpper(c) && (IsLower(previous) || (IsUpper(previous) && next_lower));
      const bool digits = IsDigit(c) != IsDigit(previous);
      if (camel || digits) flush();
    }
    word += c;
  }
  flush();
  // 3ds Max Biped names start with the biped's name: "Bip01", "Bip001".
  if (words.size() > 2 && words[0] == "bip" && IsDigit(words[1][0])) {
    words.erase(words.begin(), words.begin() + 2);
  }
  return words;
}

bool IsSide(std::string_view word) {
  for (std::string_view side : {"l", "r", "left", "right", "lft", "rgt", "rt"}) {
    if (word == side) return true;
  }
  return false;
}

struct Keywords {
  BodyPart part;
  std::vector<std::string_view> words;
};

// Checked in this order; a word matches a keyword it contains.
const std::array<Keywords, 3>& LimbAndHeadKeywords() {
  static const std::array<Keywords, 3> kKeywords = {
      Keywords{BodyPart::kTorso, {"head", "neck", "jaw", "eye", "skull", "nose", "chin"}},
      Keywords{BodyPart::kArms,
               {"shoulder", "collar", "clavicle", "scapula", "arm",   "humerus", "elbow",
                "radius",   "ulna",   "wrist",    "hand",    "palm",  "carpal",  "finger",
                "thumb",    "index",  "middle",   "ring",    "pinky", "little"}},
      Keywords{BodyPart::kLegs,
               {"leg", "thigh", "femur", "knee", "calf", "shin", "tibia", "fibula", "ankle", "foot",
                "heel", "ball", "toe"}},
  };
  return kKeywords;
}

constexpr std::string_view kTorsoKeywords[] = {"pelvis", "root", "spine", "chest",  "abdomen",
                                               "waist",  "back", "torso", "thorax", "trunk"};

bool Contains(std::string_view word, std::string_view keyword) {
  return word.find(keyword) != std::string_view::npos;
}

// "C7", "T12", "L5", "S1" (Xsens and others name the spine's segments after the vertebrae).
bool IsVertebra(std::string_view name) {
  if (name.size() < 2 || name.size() > 3) return false;
  const char region = static_cast<char>(std::tolower(static_cast<unsigned char>(name[0])));
  int number = 0;
  for (char c : name.substr(1)) {
    if (!IsDigit(c)) return false;
    number = number * 10 + (c - '0');
  }
  switch (region) {
    case 'c':
      return number >= 1 && number <= 7;
    case 't':
      return number >= 1 && number <= 12;
    case 'l':
      return number >= 1 && number <= 5;
    case 's':
      return number == 1;
    default:
      return false;
  }
}

// A side glued to a limb word, as in CMU's "lfemur" or "rhipjoint": the rest after 'l' / 'r'.
std::string_view WithoutGluedSide(std::string_view word) {
  if (word.size() > 2 && (word[0] == 'l' || word[0] == 'r')) return word.substr(1);
  return {};
}

bool StartsWithLimbWord(std::string_view rest) {
  for (const Keywords& group : LimbAndHeadKeywords()) {
    if (group.part == BodyPart::kTorso) continue;
    for (std::string_view keyword : group.words) {
      if (rest.substr(0, keyword.size()) == keyword) return true;
    }
  }
  return rest.substr(0, 3) == "hip";
}

}  // namespace

std::optional<BodyPart> GuessBodyPart(std::string_view joint_name, bool is_root) {
  if (is_root) return BodyPart::kTorso;
  const std::vector<std::string> words = WordsOf(joint_name);
  std::string joined;
  for (const std::string& word : words) joined += word;
  if (IsVertebra(joined)) return BodyPart::kTorso;
  bool sided = false;
  for (const std::string& word : words) {
    sided = sided || IsSide(word) || StartsWithLimbWord(WithoutGluedSide(word));
  }
  for (const std::string& word : words) {
    if (word.starts_with("left") || word.starts_with("right")) sided = true;
  }
  for (const Keywords& group : LimbAndHeadKeywords()) {
    for (const std::string& word : words) {
      for (std::string_view keyword : group.words) {
        if (Contains(word, keyword)) return group.part;
      }
    }
  }
  for (const std::string& word : words) {
    if (Contains(word, "hip")) return sided && word != "hips" ? BodyPart::kLegs : BodyPart::kTorso;
    if (word == "ab") return BodyPart::kTorso;
    for (std::string_view keyword : kTorsoKeywords) {
      if (Contains(word, keyword)) return BodyPart::kTorso;
    }
  }
  return std::nullopt;
}

absl::StatusOr<BodyPartMap> MapBvhJoints(const BvhSkeleton& skeleton,
                                         const BodyPartMap* overrides) {
  std::vector<BodyPartMap::Entry> entries;
  std::vector<std::string> unplaced;
  std::array<int, kBodyPartCount> joints_in{};
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const BvhJoint& joint = skeleton.joints[j];
    const bool moves = std::any_of(joint.channels.begin(), joint.channels.end(), IsRotation);
    if (joint.end_site || (j != 0 && !moves)) continue;
    std::optional<BodyPart> part;
    if (overrides != nullptr) part = overrides->Find(joint.name);
    if (!part.has_value()) part = GuessBodyPart(joint.name, j == 0);
    if (!part.has_value()) {
      unplaced.push_back(joint.name);
      continue;
    }
    if (*part != BodyPart::kIgnored) ++joints_in[static_cast<int>(*part)];
    entries.push_back({joint.name, *part});
  }
  if (!unplaced.empty()) {
    std::string names;
    for (std::size_t i = 0; i < unplaced.size() && i < kMaxNamesListed; ++i) {
      names += StrCat(i == 0 ? "" : ", ", Quote(unplaced[i]));
    }
    if (unplaced.size() > kMaxNamesListed) {
      names += StrCat(" and ", unplaced.size() - kMaxNamesListed, " more");
    }
    return absl::InvalidArgumentError(StrCat("cannot place ", unplaced.size(),
                                             unplaced.size() == 1 ? " joint" : " joints",
                                             " of the rig in torso, arms or legs by name: ", names,
                                             "; give a body part map with a line such as '",
                                             unplaced[0], " ignored' or '", unplaced[0], " arms'"));
  }
  for (int p = 0; p < kBodyPartCount; ++p) {
    if (joints_in[p] == 0) {
      return absl::InvalidArgumentError(
          StrCat("no joint of the rig is in the ", BodyPartName(static_cast<BodyPart>(p)),
                 " (a rig needs torso, arms and legs; a body part map can place joints)"));
    }
  }
  return BodyPartMap::Create(std::move(entries));
}

absl::StatusOr<BodyPartMap> ParseBodyPartMap(std::string_view text, std::string_view source_name) {
  std::vector<BodyPartMap::Entry> entries;
  std::vector<int> entry_line;
  int line_number = 0;
  for (std::size_t pos = 0; pos <= text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    line = internal::StripBlanks(line);
    if (line.empty()) continue;
    const auto error = [&](std::string_view message) {
      return absl::InvalidArgumentError(StrCat(source_name, ":", line_number, ": ", message));
    };
    if (std::size_t bad = internal::FindBinaryByte(line); bad != std::string_view::npos) {
      return error(StrCat("binary data (byte ", Quote(line.substr(bad, 1)), ") in a text file"));
    }
    const std::size_t space = line.find_last_of(" \t");
    if (space == std::string_view::npos) {
      return error(
          StrCat("expected 'joint part' (part: torso, arms, legs or ignored), got ", Quote(line)));
    }
    const std::string_view part_name = line.substr(space + 1);
    const std::string_view joint = internal::StripBlanks(line.substr(0, space));
    std::optional<BodyPart> part;
    for (BodyPart candidate :
         {BodyPart::kTorso, BodyPart::kArms, BodyPart::kLegs, BodyPart::kIgnored}) {
      if (internal::EqualsIgnoreCase(part_name, BodyPartName(candidate))) part = candidate;
    }
    if (!part.has_value()) {
      return error(StrCat("expected a body part (torso, arms, legs or ignored) after joint ",
                          Quote(joint), ", got ", Quote(part_name)));
    }
    for (std::size_t i = 0; i < entries.size(); ++i) {
      if (internal::EqualsIgnoreCase(entries[i].segment, joint)) {
        return error(
            StrCat("joint ", Quote(joint), " is placed twice (first at line ", entry_line[i], ")"));
      }
    }
    entries.push_back({std::string(joint), *part});
    entry_line.push_back(line_number);
  }
  return BodyPartMap::Create(std::move(entries));
}

std::string BodyPartMapText(const BodyPartMap& map) {
  std::string text;
  for (const BodyPartMap::Entry& entry : map.entries()) {
    text += StrCat(entry.segment, " ", BodyPartName(entry.part), "\n");
  }
  return text;
}

}  // namespace motionq
