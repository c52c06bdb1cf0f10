#include "core/progress.h"

#include <cstdio>

namespace forcechain {

void Reporter::message(const std::string& stage, const std::string& text) const {
  if (!active()) return;
  std::fprintf(stderr, "[%s] %s\n", stage.c_str(), text.c_str());
}

Progress::Progress(const Reporter& reporter, std::string label, std::size_t total, double interval)
    : reporter_(reporter),
      label_(std::move(label)),
      total_(total),
      interval_(interval),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::update(std::size_t done) {
  if (!reporter_.active()) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0;
  const double left = rate > 0 && total_ > done ? (total_ - done) / rate : 0;
  std::fprintf(stderr, "\r%s: %zu/%zu (%.3g/s, %.0f s left)   ", label_.c_str(), done, total_, rate,
               left);
  printed_ = true;
}

void Progress::finish() {
  if (printed_ && reporter_.active()) std::fprintf(stderr, "\n");
  printed_ = false;
}

}  // namespace forcechain
