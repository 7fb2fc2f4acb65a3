#pragma once
// The Bus: one host's typed view of the transport. Topics (publish/subscribe), services
// (request/response with a timeout) and timers; actions are in action.hpp. Names follow ROS:
// a topic is a string, and a topic carries one message type.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "brigade/comm/transport.hpp"
#include "brigade/core/error.hpp"

namespace brigade::comm {

/// Who sent a message, and when.
struct MessageInfo {
  HostId source;
  Time sent;
  Time received;
};

/// Unsubscribes when destroyed (or on reset()); movable, not copyable.
class Subscription {
 public:
  Subscription() = default;
  Subscription(Transport* transport, SubscriptionId id) : transport_(transport), id_(id) {}
  Subscription(Subscription&& o) noexcept : transport_(o.transport_), id_(o.id_) { o.transport_ = nullptr; }
  Subscription& operator=(Subscription&& o) noexcept {
    if (this != &o) {
      reset();
      transport_ = o.transport_;
      id_ = o.id_;
      o.transport_ = nullptr;
    }
    return *this;
  }
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;
  ~Subscription() { reset(); }
  void reset() {
    if (transport_) transport_->unsubscribe(id_);
    transport_ = nullptr;
  }
  bool active() const { return transport_ != nullptr; }

 private:
  Transport* transport_ = nullptr;
  SubscriptionId id_ = 0;
};

enum class CallStatus { Ok, Timeout };

template <class Response>
struct CallResult {
  CallStatus status = CallStatus::Timeout;
  std::optional<Response> response;
  bool ok() const { return status == CallStatus::Ok; }
};

namespace detail {
template <class Request>
struct ServiceRequest {
  std::uint64_t call_id = 0;
  HostId client;
  Request request;
};
template <class Response>
struct ServiceResponse {
  std::uint64_t call_id = 0;
  Response response;
};
inline std::string requestTopic(const std::string& service) { return service + "/_service/request"; }
inline std::string responseTopic(const std::string& service, const HostId& client) {
  return service + "/_service/response/" + client;
}
}  // namespace detail

class Bus {
 public:
  Bus(Transport& transport, HostId host) : transport_(&transport), host_(std::move(host)) {}

  const HostId& host() const { return host_; }
  Time now() const { return transport_->now(); }
  Transport& transport() const { return *transport_; }

  template <class T>
  void publish(const std::string& topic, T message) {
    Envelope e;
    e.topic = topic;
    e.type = typeid(T);
    e.payload = std::make_shared<const T>(std::move(message));
    transport_->publish(host_, std::move(e));
  }

  template <class T>
  [[nodiscard]] Subscription subscribe(const std::string& topic,
                                       std::function<void(const T&, const MessageInfo&)> callback) {
    Transport* t = transport_;
    const auto id = transport_->subscribe(host_, topic, typeid(T), [cb = std::move(callback), t](const Envelope& e) {
      cb(*static_cast<const T*>(e.payload.get()), MessageInfo{e.source, e.sent, t->now()});
    });
    return Subscription(transport_, id);
  }
  template <class T>
  [[nodiscard]] Subscription subscribe(const std::string& topic, std::function<void(const T&)> callback) {
    return subscribe<T>(topic, [cb = std::move(callback)](const T& m, const MessageInfo&) { cb(m); });
  }

  /// Runs `fn` on this host after `delay` of (simulated or real) time.
  void callAfter(Duration delay, std::function<void()> fn) {
    transport_->schedule(host_, now() + delay, std::move(fn));
  }

  /// Serves `service` on this host. One server per service name is the caller's responsibility.
  template <class Request, class Response>
  [[nodiscard]] Subscription advertise(const std::string& service,
                                       std::function<Response(const Request&, const MessageInfo&)> handler) {
    return subscribe<detail::ServiceRequest<Request>>(
        detail::requestTopic(service),
        [this, service, h = std::move(handler)](const detail::ServiceRequest<Request>& r, const MessageInfo& info) {
          publish(detail::responseTopic(service, r.client), detail::ServiceResponse<Response>{r.call_id, h(r.request, info)});
        });
  }

  /// Calls `service`; `done` runs exactly once, with the response or with Timeout after
  /// `timeout` (a lost request or response, or no server).
  template <class Request, class Response>
  void call(const std::string& service, Request request, Duration timeout,
            std::function<void(const CallResult<Response>&)> done) {
    struct Pending {
      bool finished = false;
      Subscription subscription;
      std::function<void(const CallResult<Response>&)> done;
    };
    auto pending = std::make_shared<Pending>();
    pending->done = std::move(done);
    const std::uint64_t call_id = next_call_id_++;
    pending->subscription = subscribe<detail::ServiceResponse<Response>>(
        detail::responseTopic(service, host_), [pending, call_id](const detail::ServiceResponse<Response>& r) {
          if (pending->finished || r.call_id != call_id) return;
          pending->finished = true;
          pending->done(CallResult<Response>{CallStatus::Ok, r.response});
          pending->subscription.reset();
        });
    callAfter(timeout, [pending] {
      if (pending->finished) return;
      pending->finished = true;
      pending->subscription.reset();
      pending->done(CallResult<Response>{CallStatus::Timeout, std::nullopt});
    });
    publish(detail::requestTopic(service), detail::ServiceRequest<Request>{call_id, host_, std::move(request)});
  }

 private:
  Transport* transport_;
  HostId host_;
  std::uint64_t next_call_id_ = 1;
};

}  // namespace brigade::comm
