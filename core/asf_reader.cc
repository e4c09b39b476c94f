#include "core/asf_reader.h"

#include <algorithm>
#include <optional>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "core/internal/text_scanner.h"
#include "util/file.h"
#include "util/status.h"

namespace motionq {
namespace {

using internal::NumberError;
using internal::Quote;
using internal::TokenScanner;

enum class Section {
  kNone,
  kVersion,
  kName,
  kUnits,
  kDocumentation,
  kRoot,
  kBoneData,
  kHierarchy,
  kSkin
};

struct SectionKeyword {
  std::string_view keyword;
  Section section;
};
constexpr SectionKeyword kSectionKeywords[] = {
    {"version", Section::kVersion},     {"name", Section::kName},
    {"units", Section::kUnits},         {"documentation", Section::kDocumentation},
    {"root", Section::kRoot},           {"bonedata", Section::kBoneData},
    {"hierarchy", Section::kHierarchy}, {"skin", Section::kSkin},
};

std::optional<Dof> ParseDof(std::string_view token) {
  constexpr Dof kDofs[] = {Dof::kRx, Dof::kRy, Dof::kRz,    Dof::kTx,
                           Dof::kTy, Dof::kTz, Dof::kLength};
  for (Dof dof : kDofs) {
    if (internal::EqualsIgnoreCase(token, DofName(dof))) return dof;
  }
  return std::nullopt;
}

bool IsAxisOrder(std::string_view token) {
  if (token.size() != 3) return false;
  std::string lower = internal::AsciiLower(token);
  std::sort(lower.begin(), lower.end());
  return lower == "xyz";
}

std::string DofList(const std::vector<Dof>& dofs) {
  if (dofs.empty()) return "(none)";
  std::string list;
  for (Dof dof : dofs) {
    if (!list.empty()) list += ' ';
    list.append(DofName(dof));
  }
  return list;
}

// A bone while its begin/end block is being read.
struct PendingBone {
  int begin_line = 0;
  int limits_line = 0;
  bool in_limits = false;  // numbers on the following lines continue the limits
  bool has_id = false, has_name = false, has_direction = false, has_length = false,
       has_axis = false, has_dof = false, has_limits = false;
  std::vector<double> limit_values;  // flat min, max, min, max, ...
  Segment segment;
};

// One "parent child ..." line of :hierarchy, resolved after all bones are known.
struct HierarchyLine {
  int line = 0;
  std::vector<std::string_view> names;
};

class AsfParser {
 public:
  AsfParser(std::string_view text, const AsfReaderOptions& options)
      : text_(text), options_(options) {}

  absl::StatusOr<Skeleton> Parse() {
    if (text_.size() > options_.max_bytes) {
      return absl::ResourceExhaustedError(
          internal::StrCat(options_.source_name, ": ASF is ", text_.size(),
                           " bytes, over the limit of ", options_.max_bytes));
    }
    Segment root;
    root.name = "root";
    skeleton_.segments.push_back(std::move(root));
    std::size_t pos = 0;
    while (pos < text_.size()) {
      std::size_t newline = text_.find('\n', pos);
      if (newline == std::string_view::npos) newline = text_.size();
      ++line_;
      MOTIONQ_RETURN_IF_ERROR(ParseLine(text_.substr(pos, newline - pos)));
      pos = newline + 1;
    }
    MOTIONQ_RETURN_IF_ERROR(EndSection());
    if (!seen_root_) return Error(line_, "missing :root section");
    MOTIONQ_RETURN_IF_ERROR(ResolveHierarchy());
    BuildChannels();
    return std::move(skeleton_);
  }

 private:
  absl::Status Error(int line, std::string_view message) const {
    return absl::InvalidArgumentError(
        internal::StrCat(options_.source_name, ":", line, ": ", message));
  }

  absl::Status ParseLine(std::string_view raw) {
    std::string_view line = internal::StripCarriageReturn(raw);
    if (line.size() > options_.max_line_length) {
      return absl::ResourceExhaustedError(internal::StrCat(options_.source_name, ":", line_,
                                                           ": line longer than the limit of ",
                                                           options_.max_line_length, " bytes"));
    }
    if (std::size_t bad = internal::FindBinaryByte(line); bad != std::string_view::npos) {
      return Error(line_, internal::StrCat("binary data (byte ", Quote(line.substr(bad, 1)),
                                           ") in a text file"));
    }
    std::string_view trimmed = internal::StripBlanks(line);
    if (trimmed.empty() || trimmed.front() == '#') return absl::OkStatus();
    if (trimmed.front() == ':') return StartSection(trimmed.substr(1));
    if (section_ == Section::kDocumentation) {
      if (!skeleton_.documentation.empty()) skeleton_.documentation += '\n';
      skeleton_.documentation += trimmed;
      return absl::OkStatus();
    }
    return ParseSectionLine(TokenScanner(trimmed));
  }

  absl::Status StartSection(std::string_view rest) {
    MOTIONQ_RETURN_IF_ERROR(EndSection());
    TokenScanner scanner(rest);
    std::string_view keyword = scanner.NextToken();
    section_ = Section::kNone;
    for (const SectionKeyword& entry : kSectionKeywords) {
      if (internal::EqualsIgnoreCase(keyword, entry.keyword)) section_ = entry.section;
    }
    if (section_ == Section::kNone) {
      return Error(line_,
                   internal::StrCat("unknown section ", Quote(internal::StrCat(":", keyword)),
                                    "; expected :version, :name, :units, :documentation, "
                                    ":root, :bonedata or :hierarchy"));
    }
    const int index = static_cast<int>(section_);
    if (section_seen_at_[index] != 0) {
      return Error(line_, internal::StrCat("duplicate section :", internal::AsciiLower(keyword),
                                           " (first at line ", section_seen_at_[index], ")"));
    }
    section_seen_at_[index] = line_;
    if (section_ == Section::kDocumentation) {
      std::string_view text = internal::StripBlanks(scanner.rest());
      skeleton_.documentation = std::string(text);
      return absl::OkStatus();
    }
    if (section_ == Section::kRoot) seen_root_ = true;
    if (!scanner.HasToken()) return absl::OkStatus();
    return ParseSectionLine(scanner);
  }

  absl::Status EndSection() {
    if (pending_bone_.has_value()) {
      return Error(pending_bone_->begin_line, "bone block is not closed by 'end'");
    }
    if (section_ == Section::kHierarchy && hierarchy_state_ == BlockState::kOpen) {
      return Error(section_seen_at_[static_cast<int>(Section::kHierarchy)],
                   ":hierarchy block is not closed by 'end'");
    }
    return absl::OkStatus();
  }

  absl::Status ParseSectionLine(TokenScanner scanner) {
    switch (section_) {
      case Section::kNone:
        return Error(line_, "expected a section keyword such as :version before any data");
      case Section::kVersion:
        return ParseWords(scanner, "version", &skeleton_.version);
      case Section::kName:
        return ParseWords(scanner, "name", &skeleton_.name);
      case Section::kUnits:
        return ParseUnits(scanner);
      case Section::kDocumentation:
        return absl::OkStatus();  // handled in ParseLine; unreachable
      case Section::kRoot:
        return ParseRoot(scanner);
      case Section::kBoneData:
        return ParseBoneData(scanner);
      case Section::kHierarchy:
        return ParseHierarchy(scanner);
      case Section::kSkin:
        return absl::OkStatus();
    }
    return absl::OkStatus();
  }

  // :version and :name take the words that follow, joined by single blanks.
  absl::Status ParseWords(TokenScanner& scanner, std::string_view what, std::string* out) {
    if (!out->empty()) return Error(line_, internal::StrCat("more than one ", what, " line"));
    while (scanner.HasToken()) {
      if (!out->empty()) *out += ' ';
      out->append(scanner.NextToken());
    }
    if (out->empty()) return Error(line_, internal::StrCat("expected a ", what));
    return absl::OkStatus();
  }

  absl::Status ExpectEnd(TokenScanner& scanner, std::string_view field) {
    if (!scanner.HasToken()) return absl::OkStatus();
    return Error(line_,
                 internal::StrCat("unexpected ", Quote(scanner.NextToken()), " after ", field));
  }

  absl::Status ReadNumber(TokenScanner& scanner, std::string_view field, double* value) {
    std::string_view token;
    NumberError error = scanner.NextDouble(value, &token);
    if (error == NumberError::kOk) return absl::OkStatus();
    return Error(line_, internal::StrCat(field, ": ", internal::DescribeNumberError(error, token)));
  }

  absl::Status ReadVector(TokenScanner& scanner, std::string_view field,
                          std::array<double, 3>* out) {
    for (double& value : *out) MOTIONQ_RETURN_IF_ERROR(ReadNumber(scanner, field, &value));
    return absl::OkStatus();
  }

  absl::Status ParseUnits(TokenScanner& scanner) {
    while (scanner.HasToken()) {
      std::string_view key = scanner.NextToken();
      std::string_view value = scanner.NextToken();
      if (value.empty())
        return Error(line_, internal::StrCat("expected a value for unit ", Quote(key)));
      if (internal::EqualsIgnoreCase(key, "angle")) {
        if (internal::EqualsIgnoreCase(value, "deg") ||
            internal::EqualsIgnoreCase(value, "degrees")) {
          skeleton_.units.angle = AngleUnit::kDegrees;
        } else if (internal::EqualsIgnoreCase(value, "rad") ||
                   internal::EqualsIgnoreCase(value, "radians")) {
          skeleton_.units.angle = AngleUnit::kRadians;
        } else {
          return Error(line_,
                       internal::StrCat("expected angle unit deg or rad, got ", Quote(value)));
        }
        continue;
      }
      double* target = nullptr;
      if (internal::EqualsIgnoreCase(key, "mass")) target = &skeleton_.units.mass;
      if (internal::EqualsIgnoreCase(key, "length")) target = &skeleton_.units.length;
      if (target == nullptr) {
        return Error(line_, internal::StrCat("unknown unit ", Quote(key),
                                             "; expected mass, length or angle"));
      }
      NumberError error = internal::ParseFiniteDouble(value, target);
      if (error != NumberError::kOk) {
        return Error(line_,
                     internal::StrCat(key, ": ", internal::DescribeNumberError(error, value)));
      }
    }
    return absl::OkStatus();
  }

  absl::Status ParseDofList(TokenScanner& scanner, std::vector<Dof>* dofs, bool allow_length) {
    while (scanner.HasToken()) {
      std::string_view token = scanner.NextToken();
      std::optional<Dof> dof = ParseDof(token);
      if (!dof.has_value() || (!allow_length && *dof == Dof::kLength)) {
        return Error(line_,
                     internal::StrCat("expected a dof (",
                                      allow_length ? "rx ry rz tx ty tz l" : "tx ty tz rx ry rz",
                                      "), got ", Quote(token)));
      }
      if (std::find(dofs->begin(), dofs->end(), *dof) != dofs->end()) {
        return Error(line_, internal::StrCat("dof ", DofName(*dof), " listed twice"));
      }
      dofs->push_back(*dof);
    }
    return absl::OkStatus();
  }

  absl::Status ParseAxisOrder(TokenScanner& scanner, std::string* out) {
    std::string_view order = scanner.NextToken();
    if (!IsAxisOrder(order)) {
      return Error(line_, internal::StrCat("expected an axis order such as XYZ, got ",
                                           order.empty() ? "end of line" : Quote(order)));
    }
    *out = std::string(order);
    return absl::OkStatus();
  }

  absl::Status ParseRoot(TokenScanner& scanner) {
    std::string_view key = scanner.NextToken();
    Segment& root = skeleton_.segments[0];
    if (internal::EqualsIgnoreCase(key, "order")) {
      if (!root.dofs.empty()) return Error(line_, "root order given twice");
      MOTIONQ_RETURN_IF_ERROR(ParseDofList(scanner, &root.dofs, /*allow_length=*/false));
      if (root.dofs.empty()) return Error(line_, "expected root order such as TX TY TZ RX RY RZ");
      return absl::OkStatus();
    }
    if (internal::EqualsIgnoreCase(key, "axis")) {
      MOTIONQ_RETURN_IF_ERROR(ParseAxisOrder(scanner, &skeleton_.root_axis_order));
      root.axis_order = skeleton_.root_axis_order;
      return ExpectEnd(scanner, "root axis");
    }
    if (internal::EqualsIgnoreCase(key, "position")) {
      MOTIONQ_RETURN_IF_ERROR(ReadVector(scanner, "root position", &skeleton_.root_position));
      return ExpectEnd(scanner, "root position");
    }
    if (internal::EqualsIgnoreCase(key, "orientation")) {
      MOTIONQ_RETURN_IF_ERROR(ReadVector(scanner, "root orientation", &skeleton_.root_orientation));
      return ExpectEnd(scanner, "root orientation");
    }
    return Error(line_, internal::StrCat("unknown root field ", Quote(key),
                                         "; expected order, axis, position or orientation"));
  }

  absl::Status ParseBoneData(TokenScanner& scanner) {
    const TokenScanner line_start = scanner;
    std::string_view key = scanner.NextToken();
    if (internal::EqualsIgnoreCase(key, "begin")) {
      if (pending_bone_.has_value()) {
        return Error(line_, internal::StrCat("'begin' inside the bone block opened at line ",
                                             pending_bone_->begin_line, " (missing 'end')"));
      }
      if (static_cast<int>(skeleton_.segments.size()) - 1 >= options_.max_bones) {
        return absl::ResourceExhaustedError(internal::StrCat(options_.source_name, ":", line_,
                                                             ": more than the limit of ",
                                                             options_.max_bones, " bones"));
      }
      pending_bone_.emplace();
      pending_bone_->begin_line = line_;
      return ExpectEnd(scanner, "begin");
    }
    if (!pending_bone_.has_value()) {
      return Error(line_, internal::StrCat("expected 'begin' of a bone block, got ", Quote(key)));
    }
    PendingBone& bone = *pending_bone_;
    if (internal::EqualsIgnoreCase(key, "end")) {
      MOTIONQ_RETURN_IF_ERROR(ExpectEnd(scanner, "end"));
      return FinishBone();
    }
    Segment& segment = bone.segment;
    auto once = [&](bool* seen) -> absl::Status {
      bone.in_limits = false;
      if (*seen) return Error(line_, internal::StrCat("bone field ", Quote(key), " given twice"));
      *seen = true;
      return absl::OkStatus();
    };
    if (internal::EqualsIgnoreCase(key, "id")) {
      MOTIONQ_RETURN_IF_ERROR(once(&bone.has_id));
      std::string_view token = scanner.NextToken();
      std::optional<std::int64_t> id = internal::ParseInt(token);
      if (!id.has_value() || *id < 0 || *id > 1'000'000'000) {
        return Error(line_, internal::StrCat("expected a bone id (a non-negative integer), got ",
                                             token.empty() ? "end of line" : Quote(token)));
      }
      segment.id = static_cast<int>(*id);
      return ExpectEnd(scanner, "id");
    }
    if (internal::EqualsIgnoreCase(key, "name")) {
      MOTIONQ_RETURN_IF_ERROR(once(&bone.has_name));
      std::string_view name = scanner.NextToken();
      if (name.empty()) return Error(line_, "expected a bone name");
      segment.name = std::string(name);
      return ExpectEnd(scanner, "name");
    }
    if (internal::EqualsIgnoreCase(key, "direction")) {
      MOTIONQ_RETURN_IF_ERROR(once(&bone.has_direction));
      MOTIONQ_RETURN_IF_ERROR(ReadVector(scanner, "direction", &segment.direction));
      return ExpectEnd(scanner, "direction");
    }
    if (internal::EqualsIgnoreCase(key, "length")) {
      MOTIONQ_RETURN_IF_ERROR(once(&bone.has_length));
      MOTIONQ_RETURN_IF_ERROR(ReadNumber(scanner, "length", &segment.length));
      return ExpectEnd(scanner, "length");
    }
    if (internal::EqualsIgnoreCase(key, "axis")) {
      MOTIONQ_RETURN_IF_ERROR(once(&bone.has_axis));
      MOTIONQ_RETURN_IF_ERROR(ReadVector(scanner, "axis", &segment.axis));
      MOTIONQ_RETURN_IF_ERROR(ParseAxisOrder(scanner, &segment.axis_order));
      return ExpectEnd(scanner, "axis");
    }
    if (internal::EqualsIgnoreCase(key, "dof")) {
      MOTIONQ_RETURN_IF_ERROR(once(&bone.has_dof));
      return ParseDofList(scanner, &segment.dofs, /*allow_length=*/true);
    }
    if (internal::EqualsIgnoreCase(key, "limits")) {
      MOTIONQ_RETURN_IF_ERROR(once(&bone.has_limits));
      bone.in_limits = true;
      bone.limits_line = line_;
      return ParseLimitValues(scanner);
    }
    if (internal::EqualsIgnoreCase(key, "bodymass") || internal::EqualsIgnoreCase(key, "cofmass")) {
      bone.in_limits = false;
      double ignored = 0;
      MOTIONQ_RETURN_IF_ERROR(ReadNumber(scanner, key, &ignored));
      return ExpectEnd(scanner, key);
    }
    if (bone.in_limits) return ParseLimitValues(line_start);
    return Error(line_, internal::StrCat("unknown bone field ", Quote(key),
                                         "; expected id, name, direction, length, axis, dof, "
                                         "limits or end"));
  }

  // Limits are numbers or inf/-inf (an unbounded dof); NaN is refused.
  absl::Status ParseLimitValues(TokenScanner scanner) {
    std::vector<double>& values = pending_bone_->limit_values;
    while (scanner.HasToken()) {
      double value = 0;
      std::string_view token;
      NumberError error = scanner.NextDouble(&value, &token);
      if (error == NumberError::kNotFinite && std::isinf(value)) error = NumberError::kOk;
      if (error != NumberError::kOk) {
        return Error(line_,
                     internal::StrCat("limits: ", internal::DescribeNumberError(error, token)));
      }
      // More values than any dof list allows: stop before storing them.
      if (values.size() >= 2 * 7) {
        return Error(line_, "limits: more than 7 (min max) pairs");
      }
      values.push_back(value);
    }
    return absl::OkStatus();
  }

  absl::Status FinishBone() {
    PendingBone bone = std::move(*pending_bone_);
    pending_bone_.reset();
    const int begin = bone.begin_line;
    if (!bone.has_name) return Error(begin, "bone block has no 'name'");
    for (auto [has, field] :
         {std::pair{bone.has_id, "id"}, std::pair{bone.has_direction, "direction"},
          std::pair{bone.has_length, "length"}, std::pair{bone.has_axis, "axis"}}) {
      if (!has) {
        return Error(begin,
                     internal::StrCat("bone ", Quote(bone.segment.name), " has no '", field, "'"));
      }
    }
    const std::vector<Dof>& dofs = bone.segment.dofs;
    if (bone.has_limits) {
      const std::size_t pairs = bone.limit_values.size() / 2;
      if (bone.limit_values.size() % 2 != 0 || pairs != dofs.size()) {
        return Error(bone.limits_line,
                     internal::StrCat("limits: expected ", dofs.size(), " (min max) pair",
                                      dofs.size() == 1 ? "" : "s", " for dof ", DofList(dofs),
                                      ", got ", bone.limit_values.size(), " value",
                                      bone.limit_values.size() == 1 ? "" : "s"));
      }
      for (std::size_t i = 0; i < pairs; ++i) {
        bone.segment.limits.emplace_back(bone.limit_values[2 * i], bone.limit_values[2 * i + 1]);
      }
    }
    if (std::optional<int> existing = skeleton_.FindSegment(bone.segment.name)) {
      return Error(begin, internal::StrCat("duplicate bone ", Quote(bone.segment.name),
                                           *existing == 0 ? " (the root's name)" : ""));
    }
    for (std::size_t i = 1; i < skeleton_.segments.size(); ++i) {
      if (skeleton_.segments[i].id == bone.segment.id) {
        return Error(begin, internal::StrCat("bone ", Quote(bone.segment.name), " reuses id ",
                                             bone.segment.id, " of bone ",
                                             Quote(skeleton_.segments[i].name)));
      }
    }
    bone_lines_.push_back(begin);
    skeleton_.segments.push_back(std::move(bone.segment));
    return absl::OkStatus();
  }

  absl::Status ParseHierarchy(TokenScanner& scanner) {
    std::string_view first = scanner.NextToken();
    switch (hierarchy_state_) {
      case BlockState::kBeforeBegin:
        if (!internal::EqualsIgnoreCase(first, "begin")) {
          return Error(line_,
                       internal::StrCat("expected 'begin' of the hierarchy, got ", Quote(first)));
        }
        hierarchy_state_ = BlockState::kOpen;
        return ExpectEnd(scanner, "begin");
      case BlockState::kOpen:
        if (internal::EqualsIgnoreCase(first, "end")) {
          hierarchy_state_ = BlockState::kClosed;
          return ExpectEnd(scanner, "end");
        }
        break;
      case BlockState::kClosed:
        return Error(line_, internal::StrCat("unexpected ", Quote(first),
                                             " after the end of the hierarchy"));
    }
    HierarchyLine entry{line_, {first}};
    while (scanner.HasToken()) {
      if (entry.names.size() > skeleton_.segments.size()) {
        return Error(line_, "hierarchy line lists more children than there are bones");
      }
      entry.names.push_back(scanner.NextToken());
    }
    if (entry.names.size() < 2) {
      return Error(line_, internal::StrCat("expected 'parent child ...', got only ", Quote(first)));
    }
    hierarchy_.push_back(std::move(entry));
    return absl::OkStatus();
  }

  absl::StatusOr<int> ResolveName(const HierarchyLine& entry, std::string_view name) const {
    std::optional<int> index = skeleton_.FindSegment(name);
    if (!index.has_value()) {
      return Error(entry.line, internal::StrCat("hierarchy names undefined bone ", Quote(name)));
    }
    return *index;
  }

  absl::Status ResolveHierarchy() {
    std::vector<Segment>& segments = skeleton_.segments;
    std::vector<int> parent_line(segments.size(), 0);
    for (const HierarchyLine& entry : hierarchy_) {
      MOTIONQ_ASSIGN_OR_RETURN(int parent, ResolveName(entry, entry.names[0]));
      for (std::size_t i = 1; i < entry.names.size(); ++i) {
        MOTIONQ_ASSIGN_OR_RETURN(int child, ResolveName(entry, entry.names[i]));
        const std::string& name = segments[child].name;
        if (child == 0) return Error(entry.line, "the root cannot be a child");
        if (child == parent) {
          return Error(entry.line, internal::StrCat("hierarchy cycle: bone ", Quote(name),
                                                    " is its own parent"));
        }
        if (segments[child].parent != -1) {
          return Error(entry.line, internal::StrCat("bone ", Quote(name), " has two parents: ",
                                                    Quote(segments[segments[child].parent].name),
                                                    " (line ", parent_line[child], ") and ",
                                                    Quote(segments[parent].name)));
        }
        segments[child].parent = parent;
        parent_line[child] = entry.line;
        segments[parent].children.push_back(child);
      }
    }
    const int count = static_cast<int>(segments.size());
    for (int bone = 1; bone < count; ++bone) {
      if (segments[bone].parent == -1) {
        return Error(bone_lines_[bone - 1], internal::StrCat("bone ", Quote(segments[bone].name),
                                                             " has no parent in :hierarchy"));
      }
      // Each bone has one parent, so a path longer than the bone count must loop.
      int at = bone;
      for (int steps = 0; at != 0; ++steps) {
        if (steps > count) {
          return Error(parent_line[bone],
                       internal::StrCat("hierarchy cycle through bone ", Quote(segments[bone].name),
                                        "; it is not connected to the root"));
        }
        at = segments[at].parent;
      }
    }
    return absl::OkStatus();
  }

  void BuildChannels() {
    skeleton_.channels.clear();
    skeleton_.channel_offset.clear();
    for (int s = 0; s < static_cast<int>(skeleton_.segments.size()); ++s) {
      skeleton_.channel_offset.push_back(static_cast<int>(skeleton_.channels.size()));
      for (Dof dof : skeleton_.segments[s].dofs) skeleton_.channels.push_back({s, dof});
    }
    skeleton_.channel_offset.push_back(static_cast<int>(skeleton_.channels.size()));
  }

  enum class BlockState { kBeforeBegin, kOpen, kClosed };

  const std::string_view text_;
  const AsfReaderOptions& options_;
  int line_ = 0;
  Section section_ = Section::kNone;
  int section_seen_at_[static_cast<int>(Section::kSkin) + 1] = {};
  bool seen_root_ = false;
  std::optional<PendingBone> pending_bone_;
  std::vector<int> bone_lines_;  // the 'begin' line of each bone, in :bonedata order
  BlockState hierarchy_state_ = BlockState::kBeforeBegin;
  std::vector<HierarchyLine> hierarchy_;
  Skeleton skeleton_;
};

}  // namespace

absl::StatusOr<Skeleton> ParseAsf(std::string_view text, const AsfReaderOptions& options) {
  return AsfParser(text, options).Parse();
}

absl::StatusOr<Skeleton> ReadAsfFile(const std::string& path, AsfReaderOptions options) {
  if (options.source_name.empty() || options.source_name == AsfReaderOptions().source_name) {
    options.source_name = path;
  }
  MOTIONQ_ASSIGN_OR_RETURN(std::string text, ReadFile(path, options.max_bytes));
  return ParseAsf(text, options);
}

}  // namespace motionq
