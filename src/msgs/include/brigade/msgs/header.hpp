#pragma once
// Every message carries when it was measured or decided, and in which frame (REP 105 names:
// "map", "odom", "base_link", "<robot>/lidar", ...).

#include <string>

#include "brigade/core/time.hpp"

namespace brigade::msgs {

struct Header {
  Time stamp;
  std::string frame_id;
};

}  // namespace brigade::msgs
