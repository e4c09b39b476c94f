// Synthetic motions with known answers for the quantization tests: a real CMU skeleton
// (tests/data/07.asf) whose torso, arms and legs channels oscillate with chosen amplitudes.
#ifndef MOTIONQ_TESTS_CORE_SYNTHETIC_MOTION_H_
#define MOTIONQ_TESTS_CORE_SYNTHETIC_MOTION_H_

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "core/asf_reader.h"
#include "core/body_parts.h"
#include "core/motion.h"
#include "core/skeleton.h"

namespace motionq::testing {

inline Skeleton CmuSkeleton() {
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile(MOTIONQ_TEST_DATA_DIR "/07.asf");
  EXPECT_TRUE(skeleton.ok()) << skeleton.status();
  return skeleton.ok() ? *skeleton : Skeleton{};
}

// Every channel of part p: a fixed pose offset plus amplitude[p] * sin(2 pi f t + phase),
// with a per-channel phase and frequency jitter drawn from `seed`. Time is continuous, so the
// same seed at another fps samples the same motion.
inline Motion OscillatingMotion(const Skeleton& skeleton, double seconds, double fps,
                                std::array<double, 3> amplitude, std::uint64_t seed,
                                double frequency_hz = 1.5) {
  const BodyPartChannels parts = *ResolveBodyParts(skeleton, CmuBodyPartMap());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  const int channels = skeleton.channel_count();
  std::vector<double> phase(channels), frequency(channels), offset(channels),
      channel_amplitude(channels, 0.0);
  for (int c = 0; c < channels; ++c) {
    phase[c] = 2 * std::numbers::pi * unit(rng);
    frequency[c] = frequency_hz * (0.8 + 0.4 * unit(rng));
    offset[c] = 40 * unit(rng) - 20;
  }
  for (int p = 0; p < kBodyPartCount; ++p) {
    for (int c : parts.columns[p]) channel_amplitude[c] = amplitude[p];
  }
  Motion motion;
  motion.fps = fps;
  motion.channel_count = channels;
  const int frames = static_cast<int>(std::lround(seconds * fps));
  motion.values.resize(static_cast<size_t>(frames) * channels);
  for (int t = 0; t < frames; ++t) {
    const double time = t / fps;
    for (int c = 0; c < channels; ++c) {
      motion.values[static_cast<size_t>(t) * channels + c] =
          offset[c] +
          channel_amplitude[c] * std::sin(2 * std::numbers::pi * frequency[c] * time + phase[c]);
    }
  }
  return motion;
}

}  // namespace motionq::testing

#endif  // MOTIONQ_TESTS_CORE_SYNTHETIC_MOTION_H_
