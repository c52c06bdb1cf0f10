#pragma once
// Wall-clock seconds per named stage and sub-step ("lem.assemble"), as in summary.json, and the
// process's peak resident memory at the end of chosen steps (summary.json "memory.*").
#include <chrono>
#include <map>
#include <string>

#include "core/memory.h"

namespace forcechain {

class Timings {
 public:
  void add(const std::string& name, double seconds) { seconds_[name] += seconds; }
  const std::map<std::string, double>& seconds() const { return seconds_; }
  double get(const std::string& name) const {
    auto it = seconds_.find(name);
    return it == seconds_.end() ? 0.0 : it->second;
  }

  /// The peak resident memory so far (VmHWM) and the resident memory now, at the end of step
  /// `name`. The peak only grows, so the first step whose figure reaches the run's peak is the
  /// one that set it.
  struct MemoryMark {
    double peak_mib = 0, resident_mib = 0;
  };
  void record_memory(const std::string& name) {
    memory_[name] = MemoryMark{peak_resident_mib(), forcechain::resident_mib()};
  }
  const std::map<std::string, MemoryMark>& memory() const { return memory_; }

 private:
  std::map<std::string, double> seconds_;
  std::map<std::string, MemoryMark> memory_;
};

/// Adds the seconds between construction and destruction (or stop()) to `name`.
class ScopedTimer {
 public:
  ScopedTimer(Timings& timings, std::string name)
      : timings_(&timings), name_(std::move(name)), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() { stop(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;
  double stop() {
    if (!timings_) return 0;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    timings_->add(name_, s);
    timings_ = nullptr;
    return s;
  }

 private:
  Timings* timings_;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace forcechain
