// Progress of long work on stderr: a redrawn bar on a terminal, a plain line now and then otherwise
// (logs, CI), so that neither floods the output.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

namespace cambench {

class Progress {
 public:
  // `done` items were finished before this run (a resumed run); `enabled` false prints nothing. In a
  // log a line is printed at most every `log_period`, and at least that often while the work lasts,
  // even before the first item is done: a long first episode does not look hung.
  Progress(std::string what, long total, long done, bool enabled, std::FILE* out = stderr,
           std::chrono::milliseconds log_period = std::chrono::seconds(10));
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void update(long done);
  void finish();

 private:
  void print(bool final);  // with mutex_ held
  void stop_heartbeat();
  std::string what_;
  long total_, start_, done_;
  bool enabled_, terminal_;
  std::FILE* out_;
  std::chrono::steady_clock::duration period_;
  std::chrono::steady_clock::time_point started_, last_print_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread heartbeat_;  // prints when update() has not for a period
};

}  // namespace cambench
