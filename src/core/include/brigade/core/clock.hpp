#pragma once
// One clock interface for simulated and wall time, so the autonomy code never asks which it has.

#include <chrono>

#include "brigade/core/time.hpp"

namespace brigade {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual Time now() const = 0;
};

/// Simulated time: it only moves when the scheduler moves it, and never backwards.
class SimClock final : public Clock {
 public:
  explicit SimClock(Time start = {}) : now_(start) {}
  Time now() const override { return now_; }
  /// Sets the time; throws brigade::Error if `t` is earlier than now().
  void set(Time t);
  void advance(Duration d) { set(now_ + d); }

 private:
  Time now_;
};

/// Wall-clock time since the Unix epoch (for stamping data on real robots and in logs).
class WallClock final : public Clock {
 public:
  Time now() const override;
};

/// Measures elapsed wall time for benchmarks and reports; never used to drive behaviour.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  void restart() { start_ = std::chrono::steady_clock::now(); }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  double milliseconds() const { return seconds() * 1e3; }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace brigade
