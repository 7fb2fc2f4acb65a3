#pragma once
// A scenario's communication outages (comm_outages) applied to the Bus: each cuts every link to
// and from one host, or the link between two hosts, for a window of simulated time. The trial
// calls applyCommOutages once, before running the network.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "brigade/comm/in_process_network.hpp"
#include "brigade/sim/scenario.hpp"

namespace brigade::sim {

using HostPair = std::pair<std::string, std::string>;  ///< (from, to): one direction of a link
using OutageWindows = std::vector<std::pair<Time, Time>>;

/// The outage windows per directed link, over the hosts of the team, the station ("station") and
/// `extra_hosts`, in time order per link.
std::map<HostPair, OutageWindows> commOutageWindows(const Scenario& scenario, const std::vector<std::string>& extra_hosts = {});

/// Sets every link that has an outage to `base` plus its windows (InProcessNetwork::setLink
/// replaces a link's model, so pass the model those links otherwise have); other links keep
/// theirs.
void applyCommOutages(const Scenario& scenario, comm::InProcessNetwork& network, const comm::LinkModel& base = {},
                      const std::vector<std::string>& extra_hosts = {});

}  // namespace brigade::sim
