// A one-line progress display for terminals; silent when stderr is not a terminal (logs stay clean).
#pragma once
#include <chrono>
#include <string>

namespace stribeck {

class Progress {
 public:
  Progress(std::string label, double total, bool enabled);
  static bool stderr_is_terminal();
  // done in units of total (e.g. strain); redraws at most a few times per second.
  void update(double done);
  void finish();

 private:
  std::string label_;
  double total_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace stribeck
