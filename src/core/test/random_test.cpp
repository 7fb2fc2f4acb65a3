#include <cmath>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "brigade/core/random.hpp"

namespace brigade {
namespace {

TEST(Random, PhiloxMatchesTheKnownAnswers) {
  // Known-answer vectors of the Random123 distribution for philox4x32-10.
  auto zero = philox4x32({0, 0, 0, 0}, {0, 0});
  EXPECT_EQ(zero[0], 0x6627e8d5u);
  EXPECT_EQ(zero[1], 0xe169c58du);
  EXPECT_EQ(zero[2], 0xbc57ac4cu);
  EXPECT_EQ(zero[3], 0x9b00dbd8u);
  auto ones = philox4x32({0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu},
                         {0xffffffffu, 0xffffffffu});
  EXPECT_EQ(ones[0], 0x408f276du);
  EXPECT_EQ(ones[1], 0x41c83b0eu);
  EXPECT_EQ(ones[2], 0xa20bc7c6u);
  EXPECT_EQ(ones[3], 0x6d5451fdu);
}

TEST(Random, ChildrenAreIndependentOfSiblings) {
  const RandomStream root(42);
  const double lidar = root.child("lidar").at(7).uniform();
  // Creating and using another component does not change the lidar's numbers.
  (void)root.child("gps").at(7).uniform();
  EXPECT_EQ(root.child("lidar").at(7).uniform(), lidar);
  EXPECT_NE(root.child("gps").at(7).uniform(), lidar);
  EXPECT_NE(RandomStream(43).child("lidar").at(7).uniform(), lidar);
  EXPECT_NE(root.child(1).key(), root.child(2).key());
}

TEST(Random, ItemsDoNotDependOnThreadOrder) {
  const RandomStream s = RandomStream(9).child("rays");
  constexpr int kItems = 4000;
  std::vector<double> serial(kItems), parallel(kItems);
  for (int i = 0; i < kItems; ++i) serial[i] = s.at(i).normal();
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t) {
    pool.emplace_back([&, t] {
      for (int i = kItems - 1 - t; i >= 0; i -= 4) parallel[i] = s.at(i).normal();
    });
  }
  for (auto& th : pool) th.join();
  EXPECT_EQ(serial, parallel);
}

TEST(Random, MomentsAreRight) {
  CounterRng rng = RandomStream(1).at(0);
  constexpr int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double g = rng.normal();
    sn += g;
    sn2 += g * g;
  }
  // 5-sigma bounds of the sample means for n draws.
  EXPECT_NEAR(su / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(sn / n, 0.0, 5 / std::sqrt(double(n)));
  EXPECT_NEAR(sn2 / n, 1.0, 5 * std::sqrt(2.0 / n));
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) ++counts[rng.below(7)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
}

}  // namespace
}  // namespace brigade
