#include "progress.h"

#include <unistd.h>

#include <cmath>

namespace cambench {

Progress::Progress(std::string what, long total, long done, bool enabled, std::FILE* out)
    : what_(std::move(what)),
      total_(total),
      start_(done),
      done_(done),
      enabled_(enabled && total > done),
      terminal_(isatty(fileno(out)) != 0),
      out_(out),
      started_(std::chrono::steady_clock::now()),
      last_print_(started_) {
  if (enabled_ && !terminal_ && done > 0)
    std::fprintf(out_, "%s: resuming after %ld of %ld\n", what_.c_str(), done, total);
}

void Progress::update(long done) {
  done_ = done;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since < (terminal_ ? 0.1 : 10.0)) return;  // a line every 10 s in a log
  last_print_ = now;
  print(false);
}

void Progress::finish() {
  if (!enabled_) return;
  print(true);
  enabled_ = false;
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
    std::snprintf(tail, sizeof tail, "starting");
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
