// A motion clip: a frames x channels matrix of AMC values plus its frame rate.
//
// Values are stored row-major, one frame per row, columns in Skeleton::channels order,
// angles in the unit the AMC file declared (see `angle_unit`). A Motion is a plain value:
// movable, copyable, safe to read from several threads.
#ifndef MOTIONQ_CORE_MOTION_H_
#define MOTIONQ_CORE_MOTION_H_

#include <Eigen/Core>
#include <vector>

#include "core/skeleton.h"

namespace motionq {

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

inline constexpr double kDefaultFps = 120.0;

struct Motion {
  double fps = kDefaultFps;  // AMC files carry no rate: it travels with the clip
  AngleUnit angle_unit = AngleUnit::kDegrees;
  int channel_count = 0;
  std::vector<double> values;  // frame_count() * channel_count values

  int frame_count() const {
    return channel_count == 0 ? 0 : static_cast<int>(values.size() / channel_count);
  }
  double duration_seconds() const { return fps > 0 ? frame_count() / fps : 0.0; }
  Eigen::Map<const RowMatrixXd> frames() const {
    return {values.data(), frame_count(), channel_count};
  }
};

}  // namespace motionq

#endif  // MOTIONQ_CORE_MOTION_H_
