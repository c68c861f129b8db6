#pragma once
/// Wall-clock timing of the pipeline's phases: a monotonic clock and the seconds since a start.
#include <chrono>

namespace carbody {

using Clock = std::chrono::steady_clock;

/// Seconds elapsed since `start` (steady clock: unaffected by changes of the system time).
inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace carbody
