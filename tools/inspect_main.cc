// motionq-inspect: prints what the ASF/AMC readers make of a skeleton and, optionally, a clip.
//
//   motionq-inspect --asf F.asf [--amc F.amc] [--fps N]
//
// Exit status: 0 on success (and for --help, which prints usage to stdout), 1 when a file cannot
// be read or is malformed (the reader's error message goes to stderr), 2 on bad arguments (usage
// goes to stderr).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

#include "core/amc_reader.h"
#include "core/asf_reader.h"

namespace motionq {
namespace {

constexpr char kUsage[] =
    "usage: motionq-inspect --asf F.asf [--amc F.amc] [--fps N]\n"
    "  --asf F.asf  Acclaim skeleton to read (required)\n"
    "  --amc F.amc  Acclaim motion to read with that skeleton\n"
    "  --fps N      frame rate of the motion (default 120; AMC files do not carry one)\n";

struct Arguments {
  bool help = false;
  std::string asf;
  std::optional<std::string> amc;
  double fps = kDefaultFps;
};

std::optional<double> ParsePositive(std::string_view text) {
  double value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value) ||
      value <= 0) {
    return std::nullopt;
  }
  return value;
}

// Accepts "--flag value" and "--flag=value". Returns nullopt (after printing why) on misuse.
std::optional<Arguments> ParseArguments(int argc, char** argv) {
  Arguments arguments;
  bool have_asf = false;
  for (int i = 1; i < argc; ++i) {
    std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      arguments.help = true;
      return arguments;
    }
    std::string_view flag = arg;
    std::optional<std::string_view> value;
    if (std::size_t equals = arg.find('='); equals != std::string_view::npos) {
      flag = arg.substr(0, equals);
      value = arg.substr(equals + 1);
    }
    if (flag != "--asf" && flag != "--amc" && flag != "--fps") {
      std::fprintf(stderr, "motionq-inspect: unknown argument '%s'\n", argv[i]);
      return std::nullopt;
    }
    if (!value.has_value()) {
      if (i + 1 == argc) {
        std::fprintf(stderr, "motionq-inspect: %s needs a value\n", argv[i]);
        return std::nullopt;
      }
      value = argv[++i];
    }
    if (flag == "--asf") {
      arguments.asf = std::string(*value);
      have_asf = true;
    } else if (flag == "--amc") {
      arguments.amc = std::string(*value);
    } else {
      std::optional<double> fps = ParsePositive(*value);
      if (!fps.has_value()) {
        std::fprintf(stderr, "motionq-inspect: --fps needs a positive number, got '%.*s'\n",
                     static_cast<int>(value->size()), value->data());
        return std::nullopt;
      }
      arguments.fps = *fps;
    }
  }
  if (!have_asf || arguments.asf.empty()) {
    std::fprintf(stderr, "motionq-inspect: --asf is required\n");
    return std::nullopt;
  }
  return arguments;
}

void PrintSkeleton(const Skeleton& skeleton) {
  std::printf("skeleton: %s\n", skeleton.name.empty() ? "(unnamed)" : skeleton.name.c_str());
  std::printf("units: mass %g, length %g, angle %s\n", skeleton.units.mass, skeleton.units.length,
              skeleton.units.angle == AngleUnit::kDegrees ? "deg" : "rad");
  std::printf("segments: %zu, channels: %d\n", skeleton.segments.size(), skeleton.channel_count());
  std::printf("channels per segment:\n");
  for (const Segment& segment : skeleton.segments) {
    std::string dofs;
    for (Dof dof : segment.dofs) {
      dofs += ' ';
      dofs += DofName(dof);
    }
    std::printf("  %-12s %zu%s\n", segment.name.c_str(), segment.dofs.size(), dofs.c_str());
  }
}

int Run(int argc, char** argv) {
  std::optional<Arguments> arguments = ParseArguments(argc, argv);
  if (!arguments.has_value()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  if (arguments->help) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile(arguments->asf);
  if (!skeleton.ok()) {
    std::fprintf(stderr, "motionq-inspect: %s\n", skeleton.status().ToString().c_str());
    return 1;
  }
  PrintSkeleton(*skeleton);
  if (!arguments->amc.has_value()) return 0;
  AmcReaderOptions options;
  options.fps = arguments->fps;
  absl::StatusOr<Motion> motion = ReadAmcFile(*arguments->amc, *skeleton, options);
  if (!motion.ok()) {
    std::fprintf(stderr, "motionq-inspect: %s\n", motion.status().ToString().c_str());
    return 1;
  }
  std::printf("frames: %d\n", motion->frame_count());
  std::printf("fps: %g\n", motion->fps);
  std::printf("duration: %.3f s\n", motion->duration_seconds());
  return 0;
}

}  // namespace
}  // namespace motionq

int main(int argc, char** argv) { return motionq::Run(argc, argv); }
