// motionq-inspect: prints what the ASF/AMC readers make of a skeleton and, optionally, a clip.
//
//   motionq-inspect --asf F.asf [--amc F.amc] [--fps N]
//
// Exit status: 0 on success (and for --help, which prints usage to stdout), 1 when a file cannot
// be read or is malformed (the reader's error message goes to stderr), 2 on bad arguments (usage
// goes to stderr).
#include <cstdio>
#include <optional>
#include <string>

#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "util/command_line.h"

namespace motionq {
namespace {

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
  std::string asf, amc;
  AmcReaderOptions options;
  CommandLine line("motionq-inspect --asf F.asf [--amc F.amc] [--fps N]",
                   "Prints what the ASF/AMC readers make of a skeleton and, optionally, a clip.");
  AddText(line.app(), "--asf", &asf, "F.asf", "Acclaim skeleton to read")->required();
  AddText(line.app(), "--amc", &amc, "F.amc", "Acclaim motion to read with that skeleton");
  AddNumber(line.app(), "--fps", &options.fps, 1e-3, 1e6, "N",
            "frame rate of the motion (AMC files do not carry one)");
  if (std::optional<int> exit_status = line.ParseMain(argc, argv)) return *exit_status;
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile(asf);
  if (!skeleton.ok()) {
    std::fprintf(stderr, "motionq-inspect: %s\n", skeleton.status().ToString().c_str());
    return 1;
  }
  PrintSkeleton(*skeleton);
  if (amc.empty()) return 0;
  absl::StatusOr<Motion> motion = ReadAmcFile(amc, *skeleton, options);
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
