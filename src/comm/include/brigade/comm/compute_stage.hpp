#pragma once
// Onboard computation charged in simulated time (DESIGN.md section 4: a LOAM result arrives some
// tens of milliseconds after its scan, never at once). A ComputeStage is one component on a
// robot's computer: each job takes a latency drawn from its model and jobs run one after
// another, so results leave in order and a component slower than its input rate falls behind,
// as it would on the real computer. How far behind is bounded: a job that would wait behind more
// than `max_backlog_ms` of queued work is dropped and counted (a real node's full input queue),
// so an overloaded component cannot hold an ever-growing queue of scans in memory.

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>

#include "brigade/comm/bus.hpp"
#include "brigade/core/params.hpp"
#include "brigade/core/random.hpp"

namespace brigade::comm {

struct ComputeLatency {
  double mean_ms = 20.0;    ///< typical time of one job
  double jitter_ms = 5.0;   ///< standard deviation around it
  double min_ms = 1.0;      ///< no job is faster than this
  /// Queued work ahead of a new job beyond which the job is dropped. 2 s is 80 LOAM scans of
  /// backlog: never reached by a component that keeps up (its backlog stays below one job).
  double max_backlog_ms = 2000.0;
  void visit(ParamVisitor& v) {
    v.value("mean_ms", mean_ms, "mean time of one job [ms]", {.min = 0.0, .max = 60000.0});
    v.value("jitter_ms", jitter_ms, "standard deviation of a job's time [ms]", {.min = 0.0, .max = 60000.0});
    v.value("min_ms", min_ms, "shortest job [ms]", {.min = 0.0, .max = 60000.0});
    v.value("max_backlog_ms", max_backlog_ms, "queued work beyond which a new job is dropped [ms]", {.min = 0.0, .max = 600000.0});
  }
  Duration draw(CounterRng& rng) const {
    const double ms = std::max(min_ms, mean_ms + jitter_ms * rng.normal());
    return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(ms * 1e6)));
  }
};

class ComputeStage {
 public:
  /// `stream` keys the latency of job k; the bus is the robot's own.
  ComputeStage(Bus& bus, ComputeLatency latency, const RandomStream& stream)
      : bus_(&bus), latency_(latency), stream_(stream) {}

  /// Runs `done` when a job submitted now has finished: after the jobs before it, plus its own
  /// latency. Returns the finish time, or nothing when the job was dropped (`done` never runs):
  /// the component is more than `max_backlog_ms` behind. A client with one job in flight at a
  /// time is never dropped.
  std::optional<Time> runWhenDone(std::function<void()> done) {
    const Time now = bus_->now();
    if (busy_until_ - now > std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(latency_.max_backlog_ms * 1e6)))) {
      ++dropped_;
      return std::nullopt;
    }
    auto rng = stream_.at(jobs_++);
    const Time start = std::max(now, busy_until_);
    busy_until_ = start + latency_.draw(rng);
    bus_->callAfter(busy_until_ - now, std::move(done));
    return busy_until_;
  }
  /// Publishes the job's result when it is done.
  template <class T>
  std::optional<Time> publishWhenDone(std::string topic, T message) {
    Bus* bus = bus_;
    return runWhenDone([bus, topic = std::move(topic), m = std::move(message)]() mutable { bus->publish(topic, std::move(m)); });
  }
  std::uint64_t jobs() const { return jobs_; }       ///< jobs run (dropped ones excluded)
  std::uint64_t dropped() const { return dropped_; } ///< jobs dropped because of the backlog

 private:
  Bus* bus_;
  ComputeLatency latency_;
  RandomStream stream_;
  Time busy_until_{};
  std::uint64_t jobs_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace brigade::comm
