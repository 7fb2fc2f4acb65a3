#include "brigade/robot/bus_extinguisher.hpp"

namespace brigade::robot {

BusExtinguisher::BusExtinguisher(comm::Bus& bus, std::string robot) : bus_(&bus), robot_(std::move(robot)) {
  subscriptions_.push_back(bus.subscribe<msgs::PanTiltState>(robot_ + "/pan_tilt/state", [this](const msgs::PanTiltState& m) { pan_tilt_ = m; }));
  subscriptions_.push_back(bus.subscribe<msgs::PayloadState>(robot_ + "/payload", [this](const msgs::PayloadState& m) { payload_ = m; }));
}

void BusExtinguisher::pump(bool on) {
  msgs::PumpCommand c;
  c.header = {bus_->now(), robot_ + "/base_link"};
  c.on = on;
  bus_->publish(robot_ + "/pump", c);
}

void BusExtinguisher::panTilt(const msgs::PanTiltCommand& command) { bus_->publish(robot_ + "/pan_tilt", command); }

void BusExtinguisher::magnets(msgs::MagnetCommand::Group group, bool energized) {
  msgs::MagnetCommand c;
  c.header = {bus_->now(), robot_ + "/base_link"};
  c.group = group;
  c.energized = energized;
  bus_->publish(robot_ + "/magnets", c);
}

}  // namespace brigade::robot
