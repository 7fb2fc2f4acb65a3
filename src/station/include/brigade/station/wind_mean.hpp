#pragma once
// The anemometer's readings over a sliding window and their mean, as the station relays it in
// the team state: what carries a falling blanket and a water jet, without the gusts.

#include <deque>

#include "brigade/core/time.hpp"
#include "brigade/msgs/mission.hpp"
#include "brigade/msgs/sensors.hpp"

namespace brigade::station {

class WindMean {
 public:
  explicit WindMean(double window_s) : window_s_(window_s) {}
  /// Keeps the reading and drops those older than the window before it.
  void add(const msgs::Wind& reading) {
    readings_.push_back(reading);
    while (toSeconds(reading.header.stamp - readings_.front().header.stamp) > window_s_) readings_.pop_front();
  }
  /// The team state's mean wind and its sample count (zero and none before the first reading).
  void fill(msgs::TeamState& team) const {
    team.wind.setZero();
    for (const auto& r : readings_) team.wind += r.velocity;
    team.wind_samples = static_cast<int>(readings_.size());
    if (!readings_.empty()) team.wind /= static_cast<double>(readings_.size());
  }

 private:
  double window_s_;
  std::deque<msgs::Wind> readings_;
};

}  // namespace brigade::station
