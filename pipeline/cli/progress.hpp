// Progress of long work on stderr: a bar redrawn in place on a terminal,
// plain lines otherwise (logs, CI: at most one a second, and the last step),
// and only once the work has taken more than a second, so quick runs stay
// silent; nothing at all when quiet.
#pragma once

#include <chrono>
#include <string>

namespace cli {

class Progress {
 public:
  Progress(std::string task, int total, bool quiet);
  ~Progress();
  void step(const std::string& label);  // before step k of total
  void done();

 private:
  std::string task_;
  int total_, current_ = 0;
  bool quiet_, tty_, drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_line_;
};

}  // namespace cli
