#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brigade/comm/bus.hpp"
#include "brigade/comm/in_process_network.hpp"
#include "brigade/msgs/msgs.hpp"

namespace brigade::comm {
namespace {

using std::chrono::milliseconds;

TEST(Bus, DeliversInTimeThenSequenceOrder) {
  InProcessNetwork net;
  net.setLink("uav1", "station", LinkModel{.latency = milliseconds(50)});
  Bus uav(net, "uav1"), station(net, "station");
  std::vector<std::string> log;
  auto s1 = station.subscribe<msgs::Altitude>("alt", [&](const msgs::Altitude& a, const MessageInfo& i) {
    log.push_back(fmt::format("station {} {} {}", a.height_m, i.source, i.received.nanoseconds / 1'000'000));
  });
  auto s2 = uav.subscribe<msgs::Altitude>("alt", [&](const msgs::Altitude& a, const MessageInfo& i) {
    log.push_back(fmt::format("uav {} {} {}", a.height_m, i.source, i.received.nanoseconds / 1'000'000));
  });
  uav.publish("alt", msgs::Altitude{.header = {}, .height_m = 1.0, .variance = 0});
  uav.publish("alt", msgs::Altitude{.header = {}, .height_m = 2.0, .variance = 0});
  net.runFor(milliseconds(100));
  EXPECT_THAT(log, ::testing::ElementsAre("uav 1 uav1 0", "uav 2 uav1 0", "station 1 uav1 50", "station 2 uav1 50"));
}

TEST(Bus, TopicsCarryOneType) {
  InProcessNetwork net;
  Bus bus(net, "a");
  auto s = bus.subscribe<msgs::Imu>("imu", [](const msgs::Imu&) {});
  try {
    bus.publish("imu", msgs::GpsFix{});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("topic 'imu' carries brigade::msgs::Imu, not brigade::msgs::GpsFix"));
  }
}

TEST(Bus, UnsubscribedCallbacksStop) {
  InProcessNetwork net;
  Bus bus(net, "a");
  int n = 0;
  auto s = bus.subscribe<int>("n", [&](const int&) { ++n; });
  bus.publish("n", 1);
  s.reset();  // before delivery: the message in flight is not delivered
  bus.publish("n", 2);
  net.drain();
  EXPECT_EQ(n, 0);
}

TEST(Bus, OutagesAndLossDropMessagesDeterministically) {
  auto run = [](std::uint64_t seed) {
    InProcessNetwork net(seed);
    net.setLink("a", "b", LinkModel{.latency = milliseconds(10), .jitter = milliseconds(5), .loss = 0.3,
                                    .outages = {{Time::fromSeconds(1.0), Time::fromSeconds(2.0)}}});
    Bus a(net, "a"), b(net, "b");
    std::vector<std::pair<int, std::int64_t>> got;
    auto s = b.subscribe<int>("x", [&](const int& v, const MessageInfo& i) { got.emplace_back(v, i.received.nanoseconds); });
    for (int i = 0; i < 300; ++i) {
      a.callAfter(milliseconds(10 * i), [&a, i] { a.publish("x", i); });
    }
    net.runFor(std::chrono::seconds(4));
    return std::pair{got, net.statistics()};
  };
  const auto [got, stats] = run(7);
  EXPECT_EQ(stats.dropped_outage, 100u);  // publishes at t in [1, 2) s: i = 100..199
  // 200 messages crossed a 30% loss link: 5 sigma is about 32.
  EXPECT_NEAR(static_cast<double>(stats.dropped_loss), 60.0, 33.0);
  EXPECT_EQ(got.size(), 200u - stats.dropped_loss);
  for (const auto& [v, t] : got) EXPECT_FALSE(v >= 100 && v < 200);
  EXPECT_EQ(run(7).first, got);   // same seed, same deliveries
  EXPECT_NE(run(8).first, got);   // another seed, other losses
}

TEST(Bus, ServicesAnswerAndTimeOut) {
  InProcessNetwork net;
  net.setLinkBetween("robot", "station", LinkModel{.latency = milliseconds(20)});
  Bus robot(net, "robot"), station(net, "station");
  auto server = station.advertise<int, int>("square", [](const int& x, const MessageInfo&) { return x * x; });
  std::vector<std::string> results;
  robot.call<int, int>("square", 7, milliseconds(100), [&](const CallResult<int>& r) {
    results.push_back(r.ok() ? fmt::format("ok {} at {}", *r.response, robot.now().nanoseconds / 1'000'000) : "timeout");
  });
  robot.call<int, int>("nobody_serves_this", 1, milliseconds(100), [&](const CallResult<int>& r) {
    results.push_back(r.ok() ? "ok" : fmt::format("timeout at {}", robot.now().nanoseconds / 1'000'000));
  });
  net.runFor(std::chrono::seconds(1));
  EXPECT_THAT(results, ::testing::ElementsAre("ok 49 at 40", "timeout at 100"));
}

TEST(Bus, ServiceCallsTimeOutDuringAnOutage) {
  InProcessNetwork net;
  net.setLinkBetween("robot", "station", LinkModel{.latency = milliseconds(20), .outages = {{Time{}, Time::fromSeconds(5)}}});
  Bus robot(net, "robot"), station(net, "station");
  auto server = station.advertise<int, int>("echo", [](const int& x, const MessageInfo&) { return x; });
  int timeouts = 0;
  robot.call<int, int>("echo", 1, milliseconds(500), [&](const CallResult<int>& r) { timeouts += r.ok() ? 0 : 1; });
  net.runFor(std::chrono::seconds(1));
  EXPECT_EQ(timeouts, 1);
}

}  // namespace
}  // namespace brigade::comm
