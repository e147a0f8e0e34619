// Wall-clock milliseconds since construction (or the last lap): the timings of the frame-time
// overlay (app frame, Session commands, the view's sync stages).
#pragma once
#include <chrono>

namespace bl {

class Stopwatch {
 public:
  double elapsedMs() const { return std::chrono::duration<double, std::milli>(Clock::now() - start_).count(); }
  // The time since the last lap (or the start), and a new lap begins.
  double lapMs() {
    const Clock::time_point now = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - start_).count();
    start_ = now;
    return ms;
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_ = Clock::now();
};

}  // namespace bl
