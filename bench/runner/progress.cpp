#include "progress.h"

#include <unistd.h>

#include <cmath>

namespace cambench {

Progress::Progress(std::string what, long total, long done, bool enabled, std::FILE* out,
                   std::chrono::milliseconds log_period)
    : what_(std::move(what)),
      total_(total),
      start_(done),
      done_(done),
      enabled_(enabled && total > done),
      terminal_(isatty(fileno(out)) != 0),
      out_(out),
      period_(terminal_ ? std::chrono::milliseconds(100) : log_period),
      started_(std::chrono::steady_clock::now()),
      last_print_(started_) {
  if (enabled_ && !terminal_ && done > 0)
    std::fprintf(out_, "%s: resuming after %ld of %ld\n", what_.c_str(), done, total);
  if (!enabled_) return;
  heartbeat_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      wake_.wait_until(lock, last_print_ + period_, [this] { return stopping_; });
      if (stopping_ || !enabled_) break;
      if (std::chrono::steady_clock::now() - last_print_ >= period_) {
        last_print_ = std::chrono::steady_clock::now();
        print(false);
      }
    }
  });
}

Progress::~Progress() { stop_heartbeat(); }

void Progress::stop_heartbeat() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (heartbeat_.joinable()) heartbeat_.join();
}

void Progress::update(long done) {
  const std::lock_guard<std::mutex> lock(mutex_);
  done_ = done;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_print_ < period_) return;
  last_print_ = now;
  print(false);
}

void Progress::finish() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!enabled_) return;
    print(true);
    enabled_ = false;
  }
  stop_heartbeat();
}

void Progress::print(bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done_ - start_) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : NAN;
  char tail[96];
  if (final)
    std::snprintf(tail, sizeof tail, "%.1f/s, %.0f s", rate, elapsed);
  else if (std::isfinite(eta))
    std::snprintf(tail, sizeof tail, "%.1f/s, ETA %.0f s", rate, eta);
  else
    std::snprintf(tail, sizeof tail, "%.0f s, none finished yet", elapsed);
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? static_cast<int>(kWidth * done_ / total_) : kWidth;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(out_, "\r%s [%s] %ld/%ld, %s\033[K%s", what_.c_str(), bar.c_str(), done_, total_, tail,
                 final ? "\n" : "");
  } else {
    std::fprintf(out_, "%s: %ld/%ld (%.0f%%), %s\n", what_.c_str(), done_, total_,
                 total_ > 0 ? 100.0 * static_cast<double>(done_) / static_cast<double>(total_) : 100.0, tail);
  }
  std::fflush(out_);
}

}  // namespace cambench
