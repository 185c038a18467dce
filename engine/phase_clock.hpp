// Wall time of the step's phases (PhaseSeconds): one clock and one difference for every part of the engine.
#pragma once

#include <chrono>

namespace stribeck {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace stribeck
