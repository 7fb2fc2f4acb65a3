#pragma once
// The deterministic in-process transport: one event queue in simulated time for every host, and
// a link model between each pair of hosts. Events run in order of time, then of a stable sequence
// number, so the same inputs give the same deliveries on every run and machine.

#include <map>
#include <optional>
#include <queue>
#include <set>
#include <utility>
#include <vector>

#include "brigade/comm/transport.hpp"
#include "brigade/core/clock.hpp"
#include "brigade/core/random.hpp"

namespace brigade::comm {

/// One direction of a link between two hosts. Messages within a host never go through a link.
struct LinkModel {
  Duration latency{0};
  Duration jitter{0};  ///< extra delay drawn uniformly in [0, jitter] per message
  double loss = 0.0;   ///< probability that a message is dropped, in [0, 1]
  /// [start, end) windows of simulated time in which every message is dropped.
  std::vector<std::pair<Time, Time>> outages = {};

  bool inOutage(Time t) const;
};

struct NetworkStatistics {
  std::uint64_t published = 0;
  std::uint64_t delivered = 0;
  std::uint64_t dropped_loss = 0;
  std::uint64_t dropped_outage = 0;
};

class InProcessNetwork final : public Transport {
 public:
  explicit InProcessNetwork(std::uint64_t seed = 0, Time start = {});

  /// The model of messages from `from` to `to` (one direction); the default applies otherwise.
  void setLink(const HostId& from, const HostId& to, LinkModel model);
  /// Both directions at once.
  void setLinkBetween(const HostId& a, const HostId& b, const LinkModel& model);
  void setDefaultLink(LinkModel model) { default_link_ = std::move(model); }

  /// Runs every event due at or before `t`, then sets the clock to `t`.
  void runUntil(Time t);
  void runFor(Duration d) { runUntil(now() + d); }
  /// Runs the next event, if any; returns false when the queue is empty.
  bool step();
  /// Runs events until none is left (callbacks that keep publishing make this run forever).
  void drain(std::size_t max_events = 10'000'000);
  std::size_t pendingEvents() const { return queue_.size(); }
  std::optional<Time> nextEventTime() const;
  /// The topics `host` subscribes to now, sorted, each once (what a robot-side node listens to).
  std::vector<std::string> subscribedTopics(const HostId& host) const;

  const NetworkStatistics& statistics() const { return stats_; }
  const SimClock& clock() const { return clock_; }

  Time now() const override { return clock_.now(); }
  SubscriptionId subscribe(const HostId& host, const std::string& topic, std::type_index type,
                           std::function<void(const Envelope&)> deliver) override;
  void unsubscribe(SubscriptionId id) override;
  void publish(const HostId& host, Envelope envelope) override;
  void schedule(const HostId& host, Time at, std::function<void()> fn) override;

 private:
  struct Subscriber {
    HostId host;
    std::string topic;
    std::function<void(const Envelope&)> deliver;
  };
  struct Event {
    Time at;
    std::uint64_t order;
    std::function<void()> fire;
  };
  struct Later {
    bool operator()(const Event& a, const Event& b) const {
      return a.at != b.at ? a.at > b.at : a.order > b.order;
    }
  };
  const LinkModel& link(const HostId& from, const HostId& to) const;
  void bindType(const std::string& topic, std::type_index type);
  void push(Time at, std::function<void()> fn);

  SimClock clock_;
  RandomStream random_;
  LinkModel default_link_;
  std::map<std::pair<HostId, HostId>, LinkModel> links_;
  std::map<std::pair<HostId, HostId>, std::uint64_t> link_counters_;
  std::map<std::string, std::type_index> topic_types_;
  std::map<SubscriptionId, Subscriber> subscribers_;
  std::map<std::string, std::set<SubscriptionId>> by_topic_;
  std::priority_queue<Event, std::vector<Event>, Later> queue_;
  SubscriptionId next_subscription_ = 1;
  std::uint64_t next_order_ = 0;
  std::uint64_t next_sequence_ = 0;
  NetworkStatistics stats_;
};

}  // namespace brigade::comm
