#pragma once
// What a Bus needs from the world underneath it. Users only see Bus; a transport moves typed,
// type-erased messages between hosts and runs timers. The in-process network is one transport;
// a DDS transport (ROS 2 wire names) will be another, behind the same interface.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <typeindex>

#include "brigade/core/time.hpp"

namespace brigade::comm {

/// A robot or the control station: every message names the host that sent it.
using HostId = std::string;

/// A message in flight. `payload` points to an immutable T whose type is `type`.
struct Envelope {
  std::string topic;
  HostId source;
  std::type_index type = typeid(void);
  std::shared_ptr<const void> payload;
  Time sent;
  std::uint64_t sequence = 0;  ///< global publish order, the tie-break of equal delivery times
};

using SubscriptionId = std::uint64_t;

class Transport {
 public:
  virtual ~Transport() = default;
  virtual Time now() const = 0;
  /// Delivers every later message on `topic` to `host` through `deliver`. Throws brigade::Error
  /// if the topic already carries another type.
  virtual SubscriptionId subscribe(const HostId& host, const std::string& topic, std::type_index type,
                                   std::function<void(const Envelope&)> deliver) = 0;
  virtual void unsubscribe(SubscriptionId id) = 0;
  /// Sends to every subscriber; throws brigade::Error on a type mismatch with the topic.
  virtual void publish(const HostId& host, Envelope envelope) = 0;
  /// Runs `fn` on `host` at time `at` (now if earlier).
  virtual void schedule(const HostId& host, Time at, std::function<void()> fn) = 0;
};

/// Runs `fn` on `host` at `first`, then every `period` after it (first + k * period, so the
/// times do not drift), for as long as the transport runs.
void scheduleEvery(Transport& transport, const HostId& host, Time first, Duration period, std::function<void()> fn);

/// A readable name of a C++ type for error messages ("brigade::msgs::Imu").
std::string typeName(std::type_index type);

}  // namespace brigade::comm
