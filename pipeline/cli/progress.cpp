#include "pipeline/cli/progress.hpp"

#include <cstdio>
#include <cstdlib>

#include <unistd.h>

namespace cli {

namespace {

// The timings, each overridable by the environment for tests (seconds before
// anything shows, the ticker's period, the least time between two lines
// when stderr is not a terminal).
double setting(const char* name, double fallback) {
  const char* v = std::getenv(name);
  if (v == nullptr) return fallback;
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  return end != v && x >= 0.0 ? x : fallback;
}

}  // namespace

Progress::Progress(std::string task, int total, bool quiet)
    : task_(std::move(task)),
      total_(total),
      quiet_(quiet),
      tty_(::isatty(2) != 0),
      quiet_seconds_(setting("PENUMBRA_PROGRESS_AFTER", 1.0)),
      tick_(std::chrono::milliseconds(
          static_cast<int64_t>(setting("PENUMBRA_PROGRESS_TICK_MS", 250.0)))),
      line_every_(std::chrono::milliseconds(
          static_cast<int64_t>(setting("PENUMBRA_PROGRESS_EVERY_MS", 1000.0)))),
      start_(std::chrono::steady_clock::now()) {
  if (!quiet_) ticker_ = std::thread([this] { tick(); });
}

Progress::~Progress() {
  done();
}

void Progress::step(const std::string& label) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++current_;
  label_ = label;
  draw(total_ > 0 && current_ == total_);
}

void Progress::tick() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, tick_);
    if (!stopping_ && current_ > 0) draw(false);
  }
}

void Progress::draw(bool force) {
  if (quiet_ || stopping_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < quiet_seconds_) return;
  char count[64];
  if (total_ > 0) {
    std::snprintf(count, sizeof count, "%d/%d", current_, total_);
  } else {
    std::snprintf(count, sizeof count, "step %d", current_);
  }
  if (tty_) {
    std::string bar;
    if (total_ > 0) {
      constexpr int kWidth = 24;
      const int filled = kWidth * (current_ - 1) / total_;
      bar = " [" + std::string(static_cast<size_t>(filled), '#') +
            std::string(static_cast<size_t>(kWidth - filled), '.') + "]";
    }
    std::fprintf(stderr, "\r%s%s %s %-40.40s %6.1f s", task_.c_str(), bar.c_str(), count,
                 label_.c_str(), elapsed);
  } else {
    if (drawn_ && !force && now - last_line_ < line_every_) return;
    last_line_ = now;
    std::fprintf(stderr, "%s: %s %s (%.1f s)\n", task_.c_str(), count, label_.c_str(), elapsed);
  }
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::done() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
  if (drawn_ && tty_ && !quiet_) std::fputs("\r\033[K", stderr);  // the whole line erased
}

}  // namespace cli
