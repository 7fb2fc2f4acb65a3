#pragma once
// Actions over the Bus, after ROS actions: a client sends a goal, the server accepts or rejects
// it, sends feedback while it works and one result with a final state; the client may cancel.
// Goal states follow actionlib (the tasks module maps them to the paper's task outcomes).
//
// Topics under <name>/_action/: goal, cancel (client -> server), feedback/<client>,
// status/<client> (server -> client).

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "brigade/comm/bus.hpp"

namespace brigade::comm {

enum class GoalState {
  Pending,    ///< sent, no answer yet
  Active,     ///< accepted and running
  Rejected,   ///< not accepted (actionlib's REJECTED; the paper's CANCELED)
  Succeeded,
  Aborted,    ///< failed while running
  Preempted,  ///< cancelled on the client's request
  Lost,       ///< no final answer within the client's timeout (link outage, dead server)
};

inline const char* toString(GoalState s) {
  switch (s) {
    case GoalState::Pending: return "PENDING";
    case GoalState::Active: return "ACTIVE";
    case GoalState::Rejected: return "REJECTED";
    case GoalState::Succeeded: return "SUCCEEDED";
    case GoalState::Aborted: return "ABORTED";
    case GoalState::Preempted: return "PREEMPTED";
    case GoalState::Lost: return "LOST";
  }
  return "?";
}

inline bool isFinal(GoalState s) {
  return s != GoalState::Pending && s != GoalState::Active;
}

using GoalId = std::uint64_t;

namespace detail {
template <class Goal>
struct GoalMessage {
  GoalId id = 0;
  HostId client;
  Goal goal;
};
struct CancelMessage {
  GoalId id = 0;
  HostId client;
};
template <class Feedback>
struct FeedbackMessage {
  GoalId id = 0;
  Feedback feedback;
};
template <class Result>
struct StatusMessage {
  GoalId id = 0;
  GoalState state = GoalState::Pending;
  std::optional<Result> result;  ///< with final states
};
inline std::string actionTopic(const std::string& action, const char* part) { return action + "/_action/" + part; }
inline std::string actionTopic(const std::string& action, const char* part, const HostId& client) {
  return action + "/_action/" + part + "/" + client;
}
}  // namespace detail

template <class Goal, class Feedback, class Result>
class ActionServer {
 public:
  /// One goal as the server sees it. Finishing twice is an error; after a final state the
  /// handle ignores feedback.
  class GoalHandle {
   public:
    GoalId id() const { return id_; }
    const HostId& client() const { return client_; }
    const Goal& goal() const { return goal_; }
    bool cancelRequested() const { return state_->cancel_requested; }
    bool active() const { return !state_->finished; }
    void publishFeedback(const Feedback& f) {
      if (!state_->finished) server_->bus_->publish(detail::actionTopic(server_->name_, "feedback", client_), detail::FeedbackMessage<Feedback>{id_, f});
    }
    void succeed(const Result& r) { finish(GoalState::Succeeded, r); }
    void abort(const Result& r) { finish(GoalState::Aborted, r); }
    void preempted(const Result& r) { finish(GoalState::Preempted, r); }

   private:
    friend class ActionServer;
    struct Shared {
      bool finished = false;
      bool cancel_requested = false;
    };
    void finish(GoalState s, const Result& r) {
      if (state_->finished) throw Error("action '" + server_->name_ + "': goal finished twice");
      state_->finished = true;
      server_->bus_->publish(detail::actionTopic(server_->name_, "status", client_), detail::StatusMessage<Result>{id_, s, r});
      server_->goals_.erase({client_, id_});
    }
    ActionServer* server_ = nullptr;
    GoalId id_ = 0;
    HostId client_;
    Goal goal_;
    std::shared_ptr<Shared> state_;
  };
  using HandlePtr = std::shared_ptr<GoalHandle>;

  /// `accept` decides on a new goal (return false to reject it; keep the handle to work on it);
  /// `cancel` is told when the client asks to cancel a running goal (answer with preempted()).
  ActionServer(Bus& bus, std::string name, std::function<bool(HandlePtr)> accept,
               std::function<void(HandlePtr)> cancel)
      : bus_(&bus), name_(std::move(name)), accept_(std::move(accept)), cancel_(std::move(cancel)) {
    goal_sub_ = bus.subscribe<detail::GoalMessage<Goal>>(detail::actionTopic(name_, "goal"), [this](const detail::GoalMessage<Goal>& m) { onGoal(m); });
    cancel_sub_ = bus.subscribe<detail::CancelMessage>(detail::actionTopic(name_, "cancel"), [this](const detail::CancelMessage& m) { onCancel(m); });
  }
  ActionServer(const ActionServer&) = delete;
  ActionServer& operator=(const ActionServer&) = delete;

  std::size_t activeGoals() const { return goals_.size(); }

 private:
  void onGoal(const detail::GoalMessage<Goal>& m) {
    auto h = std::make_shared<GoalHandle>();
    h->server_ = this;
    h->id_ = m.id;
    h->client_ = m.client;
    h->goal_ = m.goal;
    h->state_ = std::make_shared<typename GoalHandle::Shared>();
    goals_[{m.client, m.id}] = h;
    if (!accept_(h)) {
      goals_.erase({m.client, m.id});
      h->state_->finished = true;
      bus_->publish(detail::actionTopic(name_, "status", m.client), detail::StatusMessage<Result>{m.id, GoalState::Rejected, std::nullopt});
      return;
    }
    if (!h->state_->finished) {
      bus_->publish(detail::actionTopic(name_, "status", m.client), detail::StatusMessage<Result>{m.id, GoalState::Active, std::nullopt});
    }
  }
  void onCancel(const detail::CancelMessage& m) {
    const auto it = goals_.find({m.client, m.id});
    if (it == goals_.end()) return;
    auto h = it->second;
    h->state_->cancel_requested = true;
    cancel_(h);
  }

  Bus* bus_;
  std::string name_;
  std::function<bool(HandlePtr)> accept_;
  std::function<void(HandlePtr)> cancel_;
  std::map<std::pair<HostId, GoalId>, HandlePtr> goals_;
  Subscription goal_sub_, cancel_sub_;
};

template <class Goal, class Feedback, class Result>
class ActionClient {
 public:
  struct Callbacks {
    std::function<void(GoalState)> on_state;  ///< Active, and every final state
    std::function<void(const Feedback&)> on_feedback;
    std::function<void(GoalState, const std::optional<Result>&)> on_result;  ///< exactly once
  };

  ActionClient(Bus& bus, std::string name) : bus_(&bus), name_(std::move(name)) {
    feedback_sub_ = bus.subscribe<detail::FeedbackMessage<Feedback>>(detail::actionTopic(name_, "feedback", bus.host()), [this](const detail::FeedbackMessage<Feedback>& m) {
      const auto it = goals_.find(m.id);
      if (it != goals_.end() && it->second.callbacks.on_feedback) it->second.callbacks.on_feedback(m.feedback);
    });
    status_sub_ = bus.subscribe<detail::StatusMessage<Result>>(detail::actionTopic(name_, "status", bus.host()), [this](const detail::StatusMessage<Result>& m) { onStatus(m); });
  }
  ActionClient(const ActionClient&) = delete;
  ActionClient& operator=(const ActionClient&) = delete;

  /// Sends a goal. If no final state arrives within `timeout` the goal ends as Lost.
  GoalId sendGoal(const Goal& goal, Callbacks callbacks, Duration timeout = Duration::max()) {
    const GoalId id = next_id_++;
    goals_[id] = Tracked{GoalState::Pending, std::move(callbacks)};
    bus_->publish(detail::actionTopic(name_, "goal"), detail::GoalMessage<Goal>{id, bus_->host(), goal});
    if (timeout != Duration::max()) {
      bus_->callAfter(timeout, [this, id] { finish(id, GoalState::Lost, std::nullopt); });
    }
    return id;
  }
  /// Asks the server to cancel; the goal still ends through on_result (normally Preempted).
  void cancel(GoalId id) {
    if (goals_.count(id)) bus_->publish(detail::actionTopic(name_, "cancel"), detail::CancelMessage{id, bus_->host()});
  }
  GoalState state(GoalId id) const {
    const auto it = goals_.find(id);
    return it == goals_.end() ? GoalState::Lost : it->second.state;
  }

 private:
  struct Tracked {
    GoalState state = GoalState::Pending;
    Callbacks callbacks;
  };
  void onStatus(const detail::StatusMessage<Result>& m) {
    if (isFinal(m.state)) return finish(m.id, m.state, m.result);
    const auto it = goals_.find(m.id);
    if (it == goals_.end()) return;
    it->second.state = m.state;
    if (it->second.callbacks.on_state) it->second.callbacks.on_state(m.state);
  }
  void finish(GoalId id, GoalState s, const std::optional<Result>& r) {
    const auto it = goals_.find(id);
    if (it == goals_.end()) return;
    Callbacks cb = std::move(it->second.callbacks);
    goals_.erase(it);
    if (cb.on_state) cb.on_state(s);
    if (cb.on_result) cb.on_result(s, r);
  }

  Bus* bus_;
  std::string name_;
  GoalId next_id_ = 1;
  std::map<GoalId, Tracked> goals_;
  Subscription feedback_sub_, status_sub_;
};

}  // namespace brigade::comm
