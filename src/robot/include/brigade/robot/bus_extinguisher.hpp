#pragma once
// tasks::Extinguisher over the Bus: pump, pan & tilt and magnet commands out (<robot>/pump,
// <robot>/pan_tilt, <robot>/magnets); the unit's joints and the payload as the robot's own
// controllers report them (<robot>/pan_tilt/state, <robot>/payload).

#include <optional>
#include <string>
#include <vector>

#include "brigade/comm/bus.hpp"
#include "brigade/msgs/msgs.hpp"
#include "brigade/tasks/extinguish_behaviours.hpp"

namespace brigade::robot {

class BusExtinguisher final : public tasks::Extinguisher {
 public:
  BusExtinguisher(comm::Bus& bus, std::string robot);
  void pump(bool on) override;
  void panTilt(const msgs::PanTiltCommand& command) override;
  void magnets(msgs::MagnetCommand::Group group, bool energized) override;
  std::optional<msgs::PanTiltState> panTiltState() const override { return pan_tilt_; }
  double waterLitres() const override { return payload_ ? payload_->water_litres : 0.0; }
  /// The payload as last reported (nothing before the first report).
  const std::optional<msgs::PayloadState>& payload() const { return payload_; }

 private:
  comm::Bus* bus_;
  std::string robot_;
  std::optional<msgs::PanTiltState> pan_tilt_;
  std::optional<msgs::PayloadState> payload_;
  std::vector<comm::Subscription> subscriptions_;
};

}  // namespace brigade::robot
