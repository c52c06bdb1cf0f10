#pragma once
// Wall-clock seconds per named stage and sub-step ("lem.assemble"), as in summary.json.
#include <chrono>
#include <map>
#include <string>

namespace forcechain {

class Timings {
 public:
  void add(const std::string& name, double seconds) { seconds_[name] += seconds; }
  const std::map<std::string, double>& seconds() const { return seconds_; }
  double get(const std::string& name) const {
    auto it = seconds_.find(name);
    return it == seconds_.end() ? 0.0 : it->second;
  }

 private:
  std::map<std::string, double> seconds_;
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
