#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brigade/comm/action.hpp"
#include "brigade/comm/in_process_network.hpp"

namespace brigade::comm {
namespace {

using std::chrono::milliseconds;

struct TakeOffGoal { double height = 0; };
struct TakeOffFeedback { double current = 0; };
struct TakeOffResult { double reached = 0; };
using Server = ActionServer<TakeOffGoal, TakeOffFeedback, TakeOffResult>;
using Client = ActionClient<TakeOffGoal, TakeOffFeedback, TakeOffResult>;

// A server that climbs 1 m per 100 ms, publishing feedback, and rejects goals above 20 m.
struct Climber {
  Bus& bus;
  Server server;
  explicit Climber(Bus& b)
      : bus(b),
        server(b, "take_off",
               [this](Server::HandlePtr h) {
                 if (h->goal().height > 20) return false;
                 climb(h, 0);
                 return true;
               },
               [](Server::HandlePtr h) { h->preempted({-1}); }) {}
  void climb(Server::HandlePtr h, double at) {
    bus.callAfter(milliseconds(100), [this, h, at] {
      if (!h->active()) return;
      const double next = at + 1;
      h->publishFeedback({next});
      if (next >= h->goal().height) return h->succeed({next});
      climb(h, next);
    });
  }
};

TEST(Action, GoalRunsWithFeedbackToSuccess) {
  InProcessNetwork net;
  net.setLinkBetween("station", "uav", LinkModel{.latency = milliseconds(10)});
  Bus uav(net, "uav"), station(net, "station");
  Climber climber(uav);
  Client client(station, "take_off");
  std::vector<std::string> log;
  client.sendGoal({3.0}, {.on_state = [&](GoalState s) { log.push_back(toString(s)); },
                          .on_feedback = [&](const TakeOffFeedback& f) { log.push_back(fmt::format("at {}", f.current)); },
                          .on_result = [&](GoalState s, const std::optional<TakeOffResult>& r) {
                            log.push_back(fmt::format("result {} {}", toString(s), r ? r->reached : -99));
                          }});
  net.runFor(std::chrono::seconds(2));
  EXPECT_THAT(log, ::testing::ElementsAre("ACTIVE", "at 1", "at 2", "at 3", "SUCCEEDED", "result SUCCEEDED 3"));
  EXPECT_EQ(climber.server.activeGoals(), 0u);
}

TEST(Action, RejectedAndPreemptedGoals) {
  InProcessNetwork net;
  Bus uav(net, "uav"), station(net, "station");
  Climber climber(uav);
  Client client(station, "take_off");
  GoalState rejected = GoalState::Pending, preempted = GoalState::Pending;
  client.sendGoal({50.0}, {.on_state = {}, .on_feedback = {}, .on_result = [&](GoalState s, const auto&) { rejected = s; }});
  const GoalId id = client.sendGoal({10.0}, {.on_state = {}, .on_feedback = {}, .on_result = [&](GoalState s, const auto&) { preempted = s; }});
  net.runFor(milliseconds(350));
  EXPECT_EQ(client.state(id), GoalState::Active);
  client.cancel(id);
  net.runFor(milliseconds(100));
  EXPECT_EQ(rejected, GoalState::Rejected);
  EXPECT_EQ(preempted, GoalState::Preempted);
}

TEST(Action, GoalIsLostWhenTheLinkDies) {
  InProcessNetwork net;
  net.setLinkBetween("station", "uav", LinkModel{.latency = milliseconds(10), .outages = {{Time::fromSeconds(0.2), Time::fromSeconds(60)}}});
  Bus uav(net, "uav"), station(net, "station");
  Climber climber(uav);
  Client client(station, "take_off");
  GoalState final_state = GoalState::Pending;
  client.sendGoal({10.0}, {.on_state = {}, .on_feedback = {}, .on_result = [&](GoalState s, const auto&) { final_state = s; }},
                  std::chrono::seconds(5));
  net.runFor(std::chrono::seconds(10));
  // The UAV finishes its climb on its own (it runs everything on board); the station never hears.
  EXPECT_EQ(final_state, GoalState::Lost);
  EXPECT_EQ(climber.server.activeGoals(), 0u);
}

}  // namespace
}  // namespace brigade::comm
