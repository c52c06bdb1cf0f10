#pragma once
// Wall-clock helpers shared by the benchmark programs.
#include <algorithm>
#include <chrono>
#include <vector>

namespace forcechain::bench {

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The median of the runs' seconds (the upper one of an even count).
inline double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  return x[x.size() / 2];
}

}  // namespace forcechain::bench
