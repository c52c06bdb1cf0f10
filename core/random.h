#pragma once
// Seeded random streams: every random choice of a run comes from a stream named by the
// stage that uses it, so that results repeat exactly for a given seed.
#include <cstdint>
#include <random>
#include <string_view>

namespace forcechain {

class RandomStream {
 public:
  /// The stream for `purpose` derived from the scene's seed (FNV-1a of the purpose
  /// mixed with the seed), so that adding a stream does not change the others.
  RandomStream(std::uint64_t seed, std::string_view purpose) : engine_(mix(seed, purpose)) {}

  double uniform(double a = 0, double b = 1) {
    return std::uniform_real_distribution<double>(a, b)(engine_);
  }
  std::uint64_t next() { return engine_(); }
  std::mt19937_64& engine() { return engine_; }

 private:
  static std::uint64_t mix(std::uint64_t seed, std::string_view purpose) {
    std::uint64_t h = 1469598103934665603ull;
    for (char c : purpose) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    return h ^ (seed * 0x9E3779B97F4A7C15ull);
  }
  std::mt19937_64 engine_;
};

}  // namespace forcechain
