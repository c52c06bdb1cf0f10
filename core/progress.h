#pragma once
// Progress of long work on stderr with rate and time left (design.md: "--quiet" silences it,
// and only MPI rank 0 prints).
#include <chrono>
#include <cstddef>
#include <string>

namespace forcechain {

class Reporter {
 public:
  Reporter(bool quiet = false, bool is_root = true) : quiet_(quiet), is_root_(is_root) {}
  bool active() const { return !quiet_ && is_root_; }
  bool is_root() const { return is_root_; }
  /// One line to stderr ("[lem] 12 iterations, residual 3.1e-09").
  void message(const std::string& stage, const std::string& text) const;

 private:
  bool quiet_;
  bool is_root_;
};

/// A counter of done/total work items that prints at most every `interval` seconds.
class Progress {
 public:
  Progress(const Reporter& reporter, std::string label, std::size_t total, double interval = 1.0);
  void update(std::size_t done);
  void finish();

 private:
  const Reporter& reporter_;
  std::string label_;
  std::size_t total_;
  double interval_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

}  // namespace forcechain
