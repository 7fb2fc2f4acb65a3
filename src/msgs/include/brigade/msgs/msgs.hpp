#pragma once
// All message types.
#include "brigade/msgs/header.hpp"
#include "brigade/msgs/mission.hpp"
#include "brigade/msgs/navigation.hpp"
#include "brigade/msgs/sensors.hpp"
