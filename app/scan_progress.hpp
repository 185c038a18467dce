// The scan's progress line on stderr, on a terminal only: points done of all, running, failed, time elapsed and
// an estimate of the time left.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

namespace stribeck {

// "42s", "3m05s", "2h10m".
inline std::string duration(double s) {
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, t / 60 % 60);
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

class ScanProgress {
 public:
  ScanProgress(std::size_t total, std::size_t kept, std::size_t to_run)
      : total_(total), kept_(kept), to_run_(to_run), enabled_(isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}

  void draw(std::size_t finished, std::size_t running, std::size_t failed) {
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::string left = "time left unknown";
    if (finished > 0) left = "about " + duration(elapsed / finished * (to_run_ - finished)) + " left";
    const std::string failures = failed ? ", " + std::to_string(failed) + " failed" : "";
    std::fprintf(stderr, "\r\033[Kscan: %zu / %zu points done (%zu running%s), %s elapsed, %s", kept_ + finished,
                 total_, running, failures.c_str(), duration(elapsed).c_str(), left.c_str());
    std::fflush(stderr);
    drawn_ = true;
  }
  // Before any other line on stderr, so that it does not run into the progress line.
  void clear() {
    if (enabled_ && drawn_) std::fprintf(stderr, "\r\033[K");
  }
  void finish() {
    clear();
    drawn_ = false;
  }

 private:
  std::size_t total_, kept_, to_run_;
  bool enabled_, drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};


}  // namespace stribeck
