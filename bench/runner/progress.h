// Progress of long work on stderr: a redrawn bar on a terminal, a plain line now and then otherwise
// (logs, CI), so that neither floods the output.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace cambench {

class Progress {
 public:
  // `done` items were finished before this run (a resumed run); `enabled` false prints nothing.
  Progress(std::string what, long total, long done, bool enabled, std::FILE* out = stderr);
  void update(long done);
  void finish();

 private:
  void print(bool final);
  std::string what_;
  long total_, start_, done_;
  bool enabled_, terminal_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point started_, last_print_;
};

}  // namespace cambench
