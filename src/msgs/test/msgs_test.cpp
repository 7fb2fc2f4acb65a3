#include <gtest/gtest.h>

#include "brigade/msgs/msgs.hpp"

namespace brigade::msgs {
namespace {

TEST(Msgs, PointCloudColumnsMustMatch) {
  PointCloud c;
  c.points.resize(3);
  EXPECT_TRUE(c.consistent());
  c.ring = {0, 1};
  EXPECT_FALSE(c.consistent());
  c.ring.push_back(2);
  EXPECT_TRUE(c.consistent() && c.hasRing() && !c.hasTime());
}

TEST(Msgs, ThermalImageIsRowMajor) {
  ThermalImage img;
  img.width = 4;
  img.height = 2;
  img.celsius.assign(8, 20.0f);
  img.at(3, 1) = 110.0f;
  EXPECT_EQ(img.celsius[7], 110.0f);
}

}  // namespace
}  // namespace brigade::msgs
