#include "brigade/sim/comm_outages.hpp"

#include <algorithm>
#include <set>

namespace brigade::sim {

std::map<HostPair, OutageWindows> commOutageWindows(const Scenario& scenario, const std::vector<std::string>& extra_hosts) {
  std::set<std::string> hosts{"station"};
  for (const auto& r : scenario.spec.robots) hosts.insert(r.name);
  hosts.insert(extra_hosts.begin(), extra_hosts.end());
  std::map<HostPair, OutageWindows> out;
  for (const auto& c : scenario.spec.comm_outages) {
    const std::pair<Time, Time> window{Time::fromSeconds(c.start_s), Time::fromSeconds(c.start_s + c.duration_s)};
    const auto cut = [&](const std::string& a, const std::string& b) {
      out[{a, b}].push_back(window);
      out[{b, a}].push_back(window);
    };
    if (!c.peer.empty()) {
      cut(c.host, c.peer);
    } else {
      for (const auto& other : hosts)
        if (other != c.host) cut(c.host, other);
    }
  }
  for (auto& [link, windows] : out) std::sort(windows.begin(), windows.end());
  return out;
}

void applyCommOutages(const Scenario& scenario, comm::InProcessNetwork& network, const comm::LinkModel& base,
                      const std::vector<std::string>& extra_hosts) {
  for (const auto& [link, windows] : commOutageWindows(scenario, extra_hosts)) {
    comm::LinkModel model = base;
    model.outages.insert(model.outages.end(), windows.begin(), windows.end());
    network.setLink(link.first, link.second, std::move(model));
  }
}

}  // namespace brigade::sim
