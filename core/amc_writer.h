// Writes a Motion as AMC text that AmcReader reads back to the same values.
//
// Output: a '#' comment, :FULLY-SPECIFIED, :DEGREES or :RADIANS (from motion.angle_unit), then
// each frame's number and one line per segment with dofs, in skeleton order. Values use the
// shortest representation that parses back to the identical double (std::to_chars), so a
// write-then-read round trip is exact. Stateless and thread-safe.
#ifndef MOTIONQ_CORE_AMC_WRITER_H_
#define MOTIONQ_CORE_AMC_WRITER_H_

#include <string>

#include "core/motion.h"
#include "core/skeleton.h"

namespace motionq {

// Requires motion.channel_count == skeleton.channel_count(); otherwise returns an empty string
// (which no reader accepts as a clip).
std::string WriteAmc(const Motion& motion, const Skeleton& skeleton);

}  // namespace motionq

#endif  // MOTIONQ_CORE_AMC_WRITER_H_
