// Random window sequences for the search tests: smooth random walks (like normalised features)
// and symbol runs, of every length class the index treats apart, with exact duplicates.
#ifndef MOTIONQ_TESTS_SEARCH_RANDOM_SEQUENCES_H_
#define MOTIONQ_TESTS_SEARCH_RANDOM_SEQUENCES_H_

#include <random>
#include <vector>

#include "core/dtw.h"
#include "core/symbol.h"

namespace motionq::search {

inline std::vector<FeaturePoint> RandomWalk(std::mt19937_64& random, int length) {
  std::normal_distribution<float> step(0.0f, 0.3f);
  std::normal_distribution<float> start(0.0f, 1.0f);
  std::vector<FeaturePoint> points(length);
  FeaturePoint at = {start(random), start(random), start(random)};
  for (FeaturePoint& point : points) {
    for (float& x : at) x += step(random);
    point = at;
  }
  return points;
}

inline std::vector<Symbol> RandomRuns(std::mt19937_64& random, int length) {
  std::vector<Symbol> symbols(length);
  std::uniform_int_distribution<int> symbol(0, kSymbolCount - 1), run(1, 12);
  for (int i = 0; i < length;) {
    const Symbol s = static_cast<Symbol>(symbol(random));
    for (int r = run(random); r > 0 && i < length; --r) symbols[i++] = s;
  }
  return symbols;
}

// Lengths 1-3 (the degenerate bands), short and CMU-like ones up to 300.
inline int RandomLength(std::mt19937_64& random) {
  switch (random() % 4) {
    case 0:
      return 1 + random() % 3;
    case 1:
      return 4 + random() % 30;
    default:
      return 30 + random() % 270;
  }
}

}  // namespace motionq::search

#endif  // MOTIONQ_TESTS_SEARCH_RANDOM_SEQUENCES_H_
