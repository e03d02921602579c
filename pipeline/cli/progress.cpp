#include "pipeline/cli/progress.hpp"

#include <cstdio>

#include <unistd.h>

namespace cli {

Progress::Progress(std::string task, int total, bool quiet)
    : task_(std::move(task)),
      total_(total),
      quiet_(quiet),
      tty_(::isatty(2) != 0),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  done();
}

void Progress::step(const std::string& label) {
  ++current_;
  if (quiet_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (elapsed < 1.0 && !drawn_) return;
  if (tty_) {
    constexpr int kWidth = 24;
    const int filled = total_ > 0 ? kWidth * (current_ - 1) / total_ : 0;
    std::fprintf(stderr, "\r%s [%s%s] %d/%d %-40.40s", task_.c_str(),
                 std::string(static_cast<size_t>(filled), '#').c_str(),
                 std::string(static_cast<size_t>(kWidth - filled), '.').c_str(), current_, total_,
                 label.c_str());
  } else {
    const auto now = std::chrono::steady_clock::now();
    const bool last = total_ > 0 && current_ == total_;
    if (drawn_ && !last && now - last_line_ < std::chrono::seconds(1)) return;
    last_line_ = now;
    std::fprintf(stderr, "%s: %d/%d %s\n", task_.c_str(), current_, total_, label.c_str());
  }
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::done() {
  if (drawn_ && tty_ && !quiet_) std::fprintf(stderr, "\r%*s\r", 80, "");
  drawn_ = false;
}

}  // namespace cli
