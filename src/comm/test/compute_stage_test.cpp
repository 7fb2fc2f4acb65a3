#include <gtest/gtest.h>

#include "brigade/comm/compute_stage.hpp"
#include "brigade/comm/in_process_network.hpp"
#include "brigade/msgs/msgs.hpp"

namespace brigade::comm {
namespace {

TEST(ComputeStage, ResultsArriveAfterTheirLatencyAndInOrder) {
  InProcessNetwork net;
  Bus robot(net, "uav1");
  ComputeStage loam(robot, ComputeLatency{.mean_ms = 40, .jitter_ms = 10, .min_ms = 5}, RandomStream(1).child("loam"));
  std::vector<std::pair<double, double>> got;  // (height, receive time in ms)
  auto sub = robot.subscribe<msgs::Altitude>("odom", [&](const msgs::Altitude& a, const MessageInfo& i) {
    got.emplace_back(a.height_m, i.received.seconds() * 1e3);
  });
  // Ten inputs at 10 Hz: 40 ms jobs keep up; results come 5..~70 ms after their input.
  for (int k = 0; k < 10; ++k)
    robot.callAfter(std::chrono::milliseconds(100 * k), [&, k] { loam.publishWhenDone("odom", msgs::Altitude{{}, double(k), 0}); });
  net.runFor(std::chrono::seconds(2));
  ASSERT_EQ(got.size(), 10u);
  double mean = 0;
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(got[k].first, k);
    const double delay = got[k].second - 100.0 * k;
    EXPECT_GE(delay, 5.0);
    mean += delay / 10;
  }
  EXPECT_NEAR(mean, 40.0, 12.0);
}

TEST(ComputeStage, ASlowComponentFallsBehind) {
  InProcessNetwork net;
  Bus robot(net, "uav1");
  ComputeStage slow(robot, ComputeLatency{.mean_ms = 150, .jitter_ms = 0, .min_ms = 0}, RandomStream(1));
  std::vector<Time> done;
  for (int k = 0; k < 4; ++k) done.push_back(slow.runWhenDone([] {}));
  EXPECT_EQ(done.back(), Time::fromSeconds(0.6));  // four 150 ms jobs one after another
  // The same stream gives the same latencies.
  InProcessNetwork net2;
  Bus robot2(net2, "uav1");
  ComputeStage a(robot2, ComputeLatency{}, RandomStream(3)), b(robot2, ComputeLatency{}, RandomStream(3));
  EXPECT_EQ(a.runWhenDone([] {}), b.runWhenDone([] {}));
}

}  // namespace
}  // namespace brigade::comm
