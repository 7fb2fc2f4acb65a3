#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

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
  for (int k = 0; k < 4; ++k) done.push_back(*slow.runWhenDone([] {}));
  EXPECT_EQ(done.back(), Time::fromSeconds(0.6));  // four 150 ms jobs one after another
  // The same stream gives the same latencies.
  InProcessNetwork net2;
  Bus robot2(net2, "uav1");
  ComputeStage a(robot2, ComputeLatency{}, RandomStream(3)), b(robot2, ComputeLatency{}, RandomStream(3));
  EXPECT_EQ(a.runWhenDone([] {}), b.runWhenDone([] {}));
}

TEST(ComputeStage, AnOverloadedComponentDropsJobsBeyondItsBacklog) {
  // 150 ms jobs at 10 Hz for 60 s: unbounded, the queue would hold 30 s of work (200 scans'
  // closures) at the end. With a 1 s backlog at most ~8 jobs wait, the rest are dropped.
  InProcessNetwork net;
  Bus robot(net, "uav1");
  ComputeStage slow(robot, ComputeLatency{.mean_ms = 150, .jitter_ms = 0, .min_ms = 0, .max_backlog_ms = 1000}, RandomStream(1));
  std::vector<int> ran;
  std::vector<double> waited_ms;  // submission to result, of the jobs that ran
  std::size_t most_pending = 0;
  for (int k = 0; k < 600; ++k)
    robot.callAfter(std::chrono::milliseconds(100 * k), [&, k] {
      const Time submitted = robot.now();
      (void)slow.runWhenDone([&, k, submitted] {
        ran.push_back(k);
        waited_ms.push_back((robot.now() - submitted).count() * 1e-6);
      });
      most_pending = std::max(most_pending, net.pendingEvents());
    });
  // The 600 input events are all queued up front; the stage adds at most 1000 / 150 + 1 more.
  net.runFor(std::chrono::seconds(70));
  EXPECT_LE(most_pending, 600u + 8u);
  // It runs one job per 150 ms: 60 s / 0.15 s = 400 jobs; the others are dropped.
  EXPECT_NEAR(static_cast<double>(slow.jobs()), 400.0, 10.0);
  EXPECT_EQ(slow.jobs() + slow.dropped(), 600u);
  ASSERT_EQ(ran.size(), slow.jobs());
  EXPECT_TRUE(std::is_sorted(ran.begin(), ran.end()));
  // A job that was taken waited at most the backlog plus its own time.
  EXPECT_LE(*std::max_element(waited_ms.begin(), waited_ms.end()), 1000.0 + 150.0 + 1e-6);
}

TEST(ComputeStage, AComponentThatKeepsUpNeverDrops) {
  InProcessNetwork net;
  Bus robot(net, "uav1");
  ComputeStage loam(robot, ComputeLatency{.mean_ms = 25, .jitter_ms = 5, .min_ms = 10, .max_backlog_ms = 100}, RandomStream(2));
  std::vector<Time> finish;
  for (int k = 0; k < 100; ++k)
    robot.callAfter(std::chrono::milliseconds(100 * k), [&] { finish.push_back(*loam.runWhenDone([] {})); });
  net.runFor(std::chrono::seconds(11));
  EXPECT_EQ(loam.dropped(), 0u);
  EXPECT_EQ(finish.size(), 100u);
  // One job in flight at a time (each waits for the last): never dropped, however slow.
  ComputeStage one(robot, ComputeLatency{.mean_ms = 5000, .jitter_ms = 0, .min_ms = 0, .max_backlog_ms = 100}, RandomStream(3));
  int done = 0;
  std::function<void()> next = [&] {
    if (++done < 5) {
      ASSERT_TRUE(one.runWhenDone(next).has_value());
    }
  };
  ASSERT_TRUE(one.runWhenDone(next).has_value());
  net.runFor(std::chrono::seconds(30));
  EXPECT_EQ(done, 5);
  EXPECT_EQ(one.dropped(), 0u);
}

}  // namespace
}  // namespace brigade::comm
