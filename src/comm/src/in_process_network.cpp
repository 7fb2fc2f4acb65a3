#include "brigade/comm/in_process_network.hpp"

#include <cxxabi.h>

#include <cstdlib>

#include <fmt/format.h>

#include "brigade/core/error.hpp"

namespace brigade::comm {

std::string typeName(std::type_index type) {
  int status = 0;
  char* demangled = abi::__cxa_demangle(type.name(), nullptr, nullptr, &status);
  std::string out = status == 0 && demangled ? demangled : type.name();
  std::free(demangled);
  return out;
}

void scheduleEvery(Transport& transport, const HostId& host, Time first, Duration period, std::function<void()> fn) {
  // Each event owns the tick and hands it on to the next one; the tick itself holds only a weak
  // reference, so nothing leaks when the queue is dropped.
  auto tick = std::make_shared<std::function<void(Time)>>();
  *tick = [&transport, host, period, fn = std::move(fn), weak = std::weak_ptr<std::function<void(Time)>>(tick)](Time at) {
    fn();
    if (auto self = weak.lock()) transport.schedule(host, at + period, [self, next = at + period] { (*self)(next); });
  };
  transport.schedule(host, first, [tick, first] { (*tick)(first); });
}

bool LinkModel::inOutage(Time t) const {
  for (const auto& [start, end] : outages) {
    if (t >= start && t < end) return true;
  }
  return false;
}

InProcessNetwork::InProcessNetwork(std::uint64_t seed, Time start)
    : clock_(start), random_(RandomStream(seed).child("comm/links")) {}

void InProcessNetwork::setLink(const HostId& from, const HostId& to, LinkModel model) {
  if (!(model.loss >= 0.0 && model.loss <= 1.0)) {
    throw Error(fmt::format("link {} -> {}: loss {} is outside [0, 1]", from, to, model.loss));
  }
  if (model.latency.count() < 0 || model.jitter.count() < 0) {
    throw Error(fmt::format("link {} -> {}: latency and jitter must not be negative", from, to));
  }
  links_[{from, to}] = std::move(model);
}

void InProcessNetwork::setLinkBetween(const HostId& a, const HostId& b, const LinkModel& model) {
  setLink(a, b, model);
  setLink(b, a, model);
}

const LinkModel& InProcessNetwork::link(const HostId& from, const HostId& to) const {
  const auto it = links_.find({from, to});
  return it == links_.end() ? default_link_ : it->second;
}

void InProcessNetwork::bindType(const std::string& topic, std::type_index type) {
  const auto [it, inserted] = topic_types_.emplace(topic, type);
  if (!inserted && it->second != type) {
    throw Error(fmt::format("topic '{}' carries {}, not {}", topic, typeName(it->second), typeName(type)));
  }
}

void InProcessNetwork::push(Time at, std::function<void()> fn) {
  queue_.push(Event{std::max(at, now()), next_order_++, std::move(fn)});
}

SubscriptionId InProcessNetwork::subscribe(const HostId& host, const std::string& topic,
                                           std::type_index type,
                                           std::function<void(const Envelope&)> deliver) {
  bindType(topic, type);
  const SubscriptionId id = next_subscription_++;
  subscribers_.emplace(id, Subscriber{host, topic, std::move(deliver)});
  by_topic_[topic].insert(id);
  return id;
}

std::vector<std::string> InProcessNetwork::subscribedTopics(const HostId& host) const {
  std::set<std::string> topics;
  for (const auto& [id, s] : subscribers_)
    if (s.host == host) topics.insert(s.topic);
  return {topics.begin(), topics.end()};
}

void InProcessNetwork::unsubscribe(SubscriptionId id) {
  const auto it = subscribers_.find(id);
  if (it == subscribers_.end()) return;
  by_topic_[it->second.topic].erase(id);
  subscribers_.erase(it);
}

void InProcessNetwork::publish(const HostId& host, Envelope envelope) {
  bindType(envelope.topic, envelope.type);
  envelope.source = host;
  envelope.sent = now();
  envelope.sequence = next_sequence_++;
  ++stats_.published;
  const auto shared = std::make_shared<const Envelope>(std::move(envelope));
  const auto topic_it = by_topic_.find(shared->topic);
  if (topic_it == by_topic_.end()) return;
  for (const SubscriptionId id : topic_it->second) {  // ascending id: a stable fan-out order
    const HostId& to = subscribers_.at(id).host;
    Time at = now();
    if (to != host) {
      const LinkModel& model = link(host, to);
      if (model.inOutage(now())) {
        ++stats_.dropped_outage;
        continue;
      }
      // One random item per message and direction: independent of every other link's traffic.
      auto rng = random_.child(host + "->" + to).at(link_counters_[{host, to}]++);
      if (model.loss > 0 && rng.bernoulli(model.loss)) {
        ++stats_.dropped_loss;
        continue;
      }
      Duration delay = model.latency;
      if (model.jitter.count() > 0) {
        delay += Duration{static_cast<std::int64_t>(rng.uniform() * static_cast<double>(model.jitter.count()))};
      }
      at = now() + delay;
    }
    push(at, [this, id, shared] {
      const auto it = subscribers_.find(id);
      if (it == subscribers_.end()) return;  // unsubscribed while in flight
      ++stats_.delivered;
      it->second.deliver(*shared);
    });
  }
}

void InProcessNetwork::schedule(const HostId&, Time at, std::function<void()> fn) {
  push(at, std::move(fn));
}

std::optional<Time> InProcessNetwork::nextEventTime() const {
  if (queue_.empty()) return std::nullopt;
  return queue_.top().at;
}

bool InProcessNetwork::step() {
  if (queue_.empty()) return false;
  // Moved out, not copied: a job's closure can hold a whole scan (LOAM's registered cloud). The
  // moved-from top keeps its time and order, all that pop() compares.
  Event e = std::move(const_cast<Event&>(queue_.top()));
  queue_.pop();
  clock_.set(e.at);
  e.fire();
  return true;
}

void InProcessNetwork::runUntil(Time t) {
  while (!queue_.empty() && queue_.top().at <= t) step();
  if (t > now()) clock_.set(t);
}

void InProcessNetwork::drain(std::size_t max_events) {
  for (std::size_t n = 0; n < max_events && step(); ++n) {
  }
}

}  // namespace brigade::comm
