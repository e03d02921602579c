// Progress of long work on stderr: a bar redrawn in place on a terminal,
// plain lines otherwise (logs, CI: at most one a second), and only once the
// work has taken more than a second, so quick runs stay silent; nothing at
// all when quiet. A ticker thread redraws while a step runs, so a long pass
// shows while it runs, with the seconds so far; with no known total (a
// render's passes) it counts the steps without a bar. PENUMBRA_PROGRESS_AFTER
// (seconds), PENUMBRA_PROGRESS_TICK_MS and PENUMBRA_PROGRESS_EVERY_MS
// override the timings (for tests).
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace cli {

class Progress {
 public:
  Progress(std::string task, int total, bool quiet);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void step(const std::string& label);  // step k of total begins
  void done();                          // stops the ticker and clears the bar

 private:
  void draw(bool force);  // with mutex_ held
  void tick();

  std::string task_, label_;
  int total_, current_ = 0;
  bool quiet_, tty_, drawn_ = false, stopping_ = false;
  double quiet_seconds_;
  std::chrono::milliseconds tick_, line_every_;
  std::chrono::steady_clock::time_point start_, last_line_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::thread ticker_;
};

}  // namespace cli
