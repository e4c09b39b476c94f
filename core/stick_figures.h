// Stick figures of a clip: its rig's joints (core/kinematics.h), each placed in a body part,
// and their world positions at chosen frames, for pictures of the motion.
//
// Up is the axis along which the torso's joints lie farthest from the legs', on average over
// the frames drawn. A joint's part is the map's when the map places its segment or joint, else the
// part its name suggests (GuessBodyPart), else its parent's (a bone's tip, an End Site); none when
// no ancestor has one. Pure functions; StickFigures is a plain value.
#ifndef MOTIONQ_CORE_STICK_FIGURES_H_
#define MOTIONQ_CORE_STICK_FIGURES_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/body_parts.h"
#include "core/bvh_skeleton.h"
#include "core/motion.h"
#include "core/skeleton.h"

namespace motionq {

struct StickFigures {
  struct Joint {
    std::string name;
    int parent = -1;  // an earlier joint; -1 for the root (joint 0)
    std::optional<BodyPart> part;
  };
  std::vector<Joint> joints;
  double fps = kDefaultFps;                // the motion's, to place the frames in time
  std::vector<int> frames;                 // the frames drawn, as asked
  std::vector<Eigen::Vector3d> positions;  // row-major frames x joints, in the file's unit
  // The axis (0, 1, 2: x, y, z) and direction (+1, -1) from the legs to the torso in these
  // frames; y up when there are no leg or no torso joints.
  int up_axis = 1;
  int up_sign = 1;
};

// `count` frames spread evenly over `frame_count` frames, the first and the last included
// (one frame: the middle one); fewer when the clip has fewer frames. Empty for no frames.
std::vector<int> EvenlySpacedFrames(int frame_count, int count);

// INVALID_ARGUMENT as RigOf / PoseOf, or for a frame outside the motion.
absl::StatusOr<StickFigures> StickFiguresOf(const Skeleton& skeleton, const Motion& motion,
                                            const BodyPartMap& map, const std::vector<int>& frames);
absl::StatusOr<StickFigures> StickFiguresOf(const BvhSkeleton& skeleton, const Motion& motion,
                                            const BodyPartMap& map, const std::vector<int>& frames);

}  // namespace motionq

#endif  // MOTIONQ_CORE_STICK_FIGURES_H_
