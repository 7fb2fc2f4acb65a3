#include "trial.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <tbb/global_control.h>

#include "brigade/bt/factory.hpp"
#include "brigade/comm/in_process_network.hpp"
#include "brigade/core/clock.hpp"
#include "brigade/core/error.hpp"
#include "brigade/io/octomap_io.hpp"
#include "brigade/io/trajectory.hpp"
#include "brigade/map/likelihood_grid.hpp"
#include "brigade/map/prior_map_calibration.hpp"
#include "brigade/robot/onboard_stack.hpp"
#include "brigade/robot/team_config.hpp"
#include "brigade/sim/comm_outages.hpp"
#include "brigade/sim/simulated_odometry.hpp"
#include "brigade/sim/simulation.hpp"
#include "brigade/station/station.hpp"
#include "brigade/tasks/task_nodes.hpp"
#include "mapping_evaluation.hpp"
#include "prior_map_cache.hpp"
#include "team_check.hpp"

namespace brigade::app {

namespace {

std::string point(const Eigen::Vector3d& p) { return fmt::format("{:.3f};{:.3f};{:.3f}", p.x(), p.y(), p.z()); }

/// What evaluation records of one robot (the truth is read here only).
struct RobotRecord {
  std::string name;
  bool uav = false;
  TimedPoses truth;                  ///< 10 Hz
  TimedPoses estimate;               ///< the MCL's poses
  std::vector<msgs::TaskEvent> events;
  std::vector<Eigen::Vector3d> attacked;  ///< each FireExtinguish goal's fire position
  std::optional<std::string> mission_result;
  std::vector<comm::Subscription> subscriptions;
};


/// Robots with the same planning grid share it.
std::string navigationKey(const robot::OnboardConfig& c) {
  return fmt::format("{} {} {} {} {}", c.kind, c.navigation.resolution_m, c.navigation.inflation_m, c.navigation.body_centre_m, fmt::join(c.navigation.floor_slice_m, ","));
}

const char* eventName(msgs::TaskEvent::Kind k) {
  switch (k) {
    case msgs::TaskEvent::Kind::Started: return "started";
    case msgs::TaskEvent::Kind::Succeeded: return "succeeded";
    case msgs::TaskEvent::Kind::Aborted: return "aborted";
    case msgs::TaskEvent::Kind::Preempted: return "preempted";
    case msgs::TaskEvent::Kind::Rejected: return "rejected";
  }
  return "?";
}

/// Writes `text` to `file` through a temporary, so a file is whole or absent.
void writeWhole(const std::filesystem::path& file, const std::string& text) {
  const auto tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw FileError(file, "cannot write it");
    out << text;
    if (!out) throw FileError(file, "cannot write it");
  }
  std::filesystem::rename(tmp, file);
}

}  // namespace

nlohmann::json runTrial(const TrialRequest& request) {
  Stopwatch wall;
  std::optional<tbb::global_control> threads;
  if (request.threads > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(request.threads));
  // Everything that can be wrong with the input is checked before the simulation starts.
  sim::Scenario scenario = sim::loadScenario(request.scenario, request.seed);
  const std::filesystem::path team_file = request.team.empty() ? robot::teamFileFor(request.scenario) : request.team;
  if (!std::filesystem::exists(team_file))
    throw FileError(team_file, "no team file (give --team FILE, or put <scenario>.team.yaml beside the scenario)");
  const robot::TeamConfig team = robot::loadTeamConfig(team_file);
  checkTeamAgainstScenario(team, scenario);
  std::map<std::string, robot::OnboardConfig> configs;
  for (const auto& r : scenario.spec.robots) {
    const robot::TeamRobot& t = *team.find(r.name);
    if (r.landing_zone.size() == 3 && (t.landingZone() - Eigen::Vector3d(r.landing_zone[0], r.landing_zone[1], r.landing_zone[2])).head<2>().norm() > 0.5)
      failFile(team.file, "robot '{}': landing zone ({:.2f}, {:.2f}) is not its pad in scenario {} ({:.2f}, {:.2f})", r.name,
               t.landingZone().x(), t.landingZone().y(), scenario.file.string(), r.landing_zone[0], r.landing_zone[1]);
    if (t.mission.empty()) failFile(team.file, "robot '{}': no mission file (key 'mission')", r.name);
    robot::OnboardConfig c = robot::loadOnboardConfig(team.onboardPath(t));
    if (c.kind != r.loaded.kind)
      failFile(team.onboardPath(t), "kind '{}' but robot '{}' of scenario {} is a {}", c.kind, r.name, scenario.file.string(), r.loaded.kind);
    // The mission must load (unknown nodes, missing ports, bad XML) before anything runs.
    bt::BehaviorTreeFactory factory;
    tasks::registerMissionNodes(factory, nullptr);
    factory.registerBehaviorTreeFromFile(team.missionPath(t));
    (void)factory.createTree("");
    if (request.fast) c.odometry_source = "simulated";
    if (request.fast) c.navigation.local_planner.rate_hz = std::min(c.navigation.local_planner.rate_hz, 2.0);  // local re-plans at 2 Hz
    configs.emplace(r.name, std::move(c));
  }
  if (request.fast)
    for (auto& r : scenario.spec.robots) {
      r.loaded.lidar.columns = std::min(r.loaded.lidar.columns, 512);  // the OS1's 512 x 10 mode
    }
  const std::uint64_t seed = scenario.spec.seed;
  const std::filesystem::path out = request.out.empty() ? std::filesystem::path("runs") / fmt::format("{}-{}", scenario.spec.name, seed) : request.out;
  if (std::filesystem::exists(out) && !std::filesystem::is_directory(out)) throw FileError(out, "--out must be a folder, this is a file");

  // The prior map: given, or from the cache (mapping first).
  std::filesystem::path map_dir = request.prior_map;
  bool mapped = false;
  if (map_dir.empty()) {
    PriorMapCacheRequest c;
    c.scenario = request.scenario;
    c.team = team_file;
    c.cache_dir = request.cache_dir;
    c.live = request.live;
    map_dir = ensurePriorMap(c, mapped);
  }
  for (const char* f : {"map.bt", "calibration.yaml"})
    if (!std::filesystem::exists(map_dir / f)) throw FileError(map_dir / f, "the prior map folder lacks it (run brigade map build)");
  const map::VoxelGrid prior = map::voxelGridFromOctomap(io::readOctomap(map_dir / "map.bt"));
  const map::PriorMapCalibration calibration = map::loadPriorMapCalibration(map_dir / "calibration.yaml");
  std::map<double, std::unique_ptr<map::LikelihoodGrid>> likelihoods;
  std::map<std::string, std::unique_ptr<map::NavGrid>> nav_grids;
  for (const auto& [name, c] : configs) {
    if (!likelihoods.count(c.localization.sigma_m))
      likelihoods[c.localization.sigma_m] = std::make_unique<map::LikelihoodGrid>(
          map::LikelihoodGrid::loadOrBuild(prior, c.localization.sigma_m, request.cache_dir / "likelihood"));
    const std::string key = navigationKey(c);
    if (!nav_grids.count(key)) nav_grids[key] = std::make_unique<map::NavGrid>(robot::navigationGrid(c, prior));
  }

  std::filesystem::create_directories(out);
  comm::InProcessNetwork network(seed);
  sim::applyCommOutages(scenario, network);
  const sim::ZoneSpec takeoff_zone = scenario.spec.takeoff_zone;
  const double duration = std::min(request.max_seconds.value_or(scenario.spec.duration_s), scenario.spec.duration_s);
  sim::Simulation simulation(std::move(scenario), network);
  const auto& spec = simulation.scenario().spec;

  // The robots: each its own host and onboard stack.
  std::vector<std::unique_ptr<comm::Bus>> buses;
  std::vector<std::unique_ptr<sim::SimulatedOdometry>> simulated_odometry;
  std::vector<std::unique_ptr<robot::OnboardStack>> stacks;
  std::vector<std::unique_ptr<RobotRecord>> records;
  const RandomStream root(seed);
  for (const auto& r : spec.robots) {
    const robot::TeamRobot& t = *team.find(r.name);
    const robot::OnboardConfig& c = configs.at(r.name);
    buses.push_back(std::make_unique<comm::Bus>(network, r.name));
    comm::Bus& bus = *buses.back();
    if (c.odometry_source == "simulated")
      simulated_odometry.push_back(std::make_unique<sim::SimulatedOdometry>(simulation, network, r.name, sim::SimulatedOdometryParams{},
                                                                           root.child("simulated_odometry").child(r.name)));
    robot::PriorMapView view;
    view.grid = &prior;
    view.likelihood = likelihoods.at(c.localization.sigma_m).get();
    view.navigation = nav_grids.at(navigationKey(c)).get();
    view.calibration = calibration;
    stacks.push_back(std::make_unique<robot::OnboardStack>(bus, team, t, c, view, root.child("robot").child(r.name), out));

    auto rec = std::make_unique<RobotRecord>();
    rec->name = r.name;
    rec->uav = c.kind == "uav";
    RobotRecord* raw = rec.get();
    rec->subscriptions.push_back(bus.subscribe<msgs::Odometry>("/sim/" + r.name + "/ground_truth", [raw](const msgs::Odometry& g) {
      const double s = g.header.stamp.seconds();
      if (raw->truth.t.empty() || s - raw->truth.t.back() >= 0.1 - 1e-9) raw->truth.add(s, g.pose);
    }));
    rec->subscriptions.push_back(bus.subscribe<msgs::Pose>(r.name + "/pose", [raw](const msgs::Pose& p) { raw->estimate.add(p.header.stamp.seconds(), p.pose); }));
    rec->subscriptions.push_back(bus.subscribe<msgs::TaskEvent>(r.name + "/task_events", [raw](const msgs::TaskEvent& e) { raw->events.push_back(e); }));
    rec->subscriptions.push_back(bus.subscribe<comm::detail::GoalMessage<tasks::FireExtinguishGoal>>(
        tasks::taskAction(r.name, "fire_extinguish") + "/_action/goal",
        [raw](const comm::detail::GoalMessage<tasks::FireExtinguishGoal>& g) { raw->attacked.push_back(g.goal.fire_position); }));
    records.push_back(std::move(rec));
  }

  // The station, from the team file.
  comm::Bus station_bus(network, "station");
  std::vector<station::StationRobot> station_robots;
  for (const robot::TeamRobot* t : team.launchSequence()) {
    station::StationRobot s;
    s.name = t->name;
    s.uav = configs.at(t->name).kind == "uav";
    s.launch_delay_s = t->launch_delay_s;
    s.mission.tree_file = std::filesystem::absolute(team.missionPath(*t)).string();
    const Eigen::Vector3d pad = t->landingZone();
    const double cruise = t->altitude_band.size() == 2 ? t->altitude_band[0] : 4.0;
    s.mission.inputs = {{"home", point(pad + Eigen::Vector3d(0, 0, s.uav ? cruise : 0.0))}, {"landing_zone", point(pad)}};
    station_robots.push_back(std::move(s));
  }
  station::StationParams sp;
  sp.min_uav_separation_m = team.min_uav_separation_m;
  if (!team.takeoff_zone.empty()) {
    sp.takeoff_min = {team.takeoff_zone.min[0], team.takeoff_zone.min[1]};
    sp.takeoff_max = {team.takeoff_zone.max[0], team.takeoff_zone.max[1]};
  }
  station::Station station(station_bus, std::move(station_robots), sp);
  // The station has the team's prior map too: occupied cells on the segment between two UAVs (a
  // slab between floors) keep them from meeting there.
  station.setStructureBetween([&prior](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const double step = 0.5 * prior.geometry().resolution;
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int i = 1; i < n; ++i)
      if (prior.atWorld(a + (b - a) * (static_cast<double>(i) / n)) == map::CellState::Occupied) return true;
    return false;
  });

  // The UAVs' separation, from the truth: airborne and outside the take-off zone.
  double min_separation = std::numeric_limits<double>::infinity();
  comm::Bus eval_bus(network, "evaluation");
  std::function<void()> measure = [&] {
    std::vector<Eigen::Vector3d> flying;
    for (std::size_t i = 0; i < simulation.robotCount(); ++i) {
      if (!records[i]->uav) continue;
      const auto tr = simulation.truth(i);
      if (tr.airborne && !(takeoff_zone.contains(tr.pose.translation()) && !takeoff_zone.empty())) flying.push_back(tr.pose.translation());
    }
    for (std::size_t a = 0; a < flying.size(); ++a)
      for (std::size_t b = a + 1; b < flying.size(); ++b) min_separation = std::min(min_separation, (flying[a] - flying[b]).norm());
    eval_bus.callAfter(std::chrono::milliseconds(100), measure);
  };

  simulation.start();
  station.start();
  eval_bus.callAfter(std::chrono::milliseconds(100), measure);
  double t = 0;
  int all_done_for = 0;
  while (t < duration) {
    t = std::min(duration, t + 1.0);
    network.runUntil(Time::fromSeconds(t));
    bool all_done = true;
    for (const auto& s : stacks) all_done = all_done && !s->executor().running() && station.launched(s->name());
    for (std::size_t i = 0; i < simulation.robotCount() && all_done; ++i) all_done = !simulation.truth(i).airborne;
    all_done_for = all_done ? all_done_for + 1 : 0;
    if (request.live && (static_cast<int>(t) % 5 == 0 || all_done_for == 5)) {
      const auto score = simulation.score();
      int out_count = 0;
      for (const auto& f : score.fires) out_count += f.points > 0;
      std::cout << fmt::format("\r[trial] sim {:4.0f} s  fires out {}/{}  score {:5.1f}  time left {:4.0f} s   ", t, out_count,
                               score.fires.size(), score.total, std::max(0.0, simulation.timeLimitSeconds() - t))
                << std::flush;
    }
    if (all_done_for >= 5) break;  // every mission over and every robot on the ground
  }
  if (request.live) std::cout << "\n";
  const double wall_s = wall.seconds();

  // result.json
  const auto score = simulation.score();
  const auto outcomes = simulation.fireOutcomes();
  nlohmann::json fires = nlohmann::json::array();
  for (std::size_t i = 0; i < simulation.fires().size(); ++i) {
    const auto& f = simulation.fires()[i];
    nlohmann::json by = nlohmann::json::array();
    for (const auto& c : outcomes[i].contributions)
      by.push_back({{"robot", c.robot}, {"water_on_target_l", c.water_on_target_l}, {"covered_fraction", c.covered_fraction}});
    nlohmann::json j = {{"name", f.name}, {"kind", sim::fireKindName(f.kind)}, {"floor", f.floor},
                        {"position", {f.position.x(), f.position.y(), f.position.z()}},
                        {"weight", score.fires[i].weight}, {"points", score.fires[i].points}, {"by", by}};
    if (f.kind == msgs::FireKind::Outdoor) j["covered_fraction"] = outcomes[i].covered_fraction;
    else j["water_on_target_l"] = outcomes[i].water_on_target_l;
    fires.push_back(j);
  }
  // The team's plan: the fire each attack went for (the true fire nearest its goal); "retask"
  // marks the attacks the station awarded (re-tasking), and an award not attacked is listed too.
  auto nearestFire = [&](const Eigen::Vector3d& p) {
    std::size_t best = 0;
    double best_d = 1e9;
    for (std::size_t i = 0; i < simulation.fires().size(); ++i) {
      const double d = (simulation.fires()[i].position - p).norm();
      if (d < best_d) best_d = d, best = i;
    }
    return std::make_pair(simulation.fires().empty() ? std::string() : simulation.fires()[best].name, best_d);
  };
  const auto& awards = station.statistics().awards;
  nlohmann::json allocation = nlohmann::json::object();
  for (const auto& r : records) {
    nlohmann::json list = nlohmann::json::array();
    std::vector<bool> award_attacked(awards.size(), false);
    for (const auto& p : r->attacked) {
      const auto [fire, error] = nearestFire(p);
      bool retask = false;
      for (std::size_t k = 0; k < awards.size(); ++k)
        if (awards[k].robot == r->name && !awards[k].failed && (awards[k].fire - p).norm() < 2.0) retask = award_attacked[k] = true;
      list.push_back({{"fire", fire}, {"goal_error_m", error}, {"retask", retask}, {"attacked", true}});
    }
    for (std::size_t k = 0; k < awards.size(); ++k)
      if (awards[k].robot == r->name && !awards[k].failed && !award_attacked[k]) {
        const auto [fire, error] = nearestFire(awards[k].fire);
        list.push_back({{"fire", fire}, {"goal_error_m", error}, {"retask", true}, {"attacked", false}});
      }
    allocation[r->name] = list;
  }
  // The station's re-tasking: every offer it made and every award (docs/trial.md).
  nlohmann::json retask = {{"offers", station.statistics().offers}, {"awards", nlohmann::json::array()}};
  for (const auto& a : awards)
    retask["awards"].push_back({{"offer_id", a.offer_id}, {"robot", a.robot}, {"reported_by", a.reported_by}, {"fire", nearestFire(a.fire).first},
                                {"position", {a.fire.x(), a.fire.y(), a.fire.z()}}, {"tree", a.tree_id}, {"time_s", a.time_s},
                                {"path_cost_m", a.path_cost_m}, {"bids", a.bids}, {"accepted", a.accepted}, {"failed", a.failed}});
  nlohmann::json collisions = nlohmann::json::array();
  for (const auto& c : simulation.statistics().collisions) collisions.push_back({{"robot", c.robot}, {"time_s", c.time_s}, {"with", c.with}});
  nlohmann::json rmse = nlohmann::json::object();
  std::string timeline = "robot,task,start_s,end_s,outcome,message\n";
  for (const auto& r : records) {
    double sq = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < r->estimate.size(); ++i)
      if (r->truth.covers(r->estimate.t[i])) {
        sq += (r->estimate.poses[i].translation() - r->truth.at(r->estimate.t[i]).translation()).squaredNorm();
        ++n;
      }
    rmse[r->name] = n ? std::sqrt(sq / static_cast<double>(n)) : 0.0;
    io::writeTumTrajectory(out / fmt::format("trajectory_est_{}.tum", r->name), toTrajectory(r->estimate));
    io::writeTumTrajectory(out / fmt::format("trajectory_true_{}.tum", r->name), toTrajectory(r->truth));
    std::map<std::string, double> open;
    for (const auto& e : r->events) {
      if (e.kind == msgs::TaskEvent::Kind::Started) {
        open[e.task] = e.header.stamp.seconds();
      } else if (e.kind == msgs::TaskEvent::Kind::Rejected) {
        timeline += fmt::format("{},{},{:.2f},{:.2f},rejected,\"{}\"\n", r->name, e.task, e.header.stamp.seconds(), e.header.stamp.seconds(), e.message);
      } else if (open.count(e.task)) {
        std::string msg = e.message;
        std::replace(msg.begin(), msg.end(), '"', '\'');
        timeline += fmt::format("{},{},{:.2f},{:.2f},{},\"{}\"\n", r->name, e.task, open[e.task], e.header.stamp.seconds(), eventName(e.kind), msg);
        open.erase(e.task);
      }
    }
    for (const auto& [task, start] : open) timeline += fmt::format("{},{},{:.2f},{:.2f},running,\"\"\n", r->name, task, start, t);
  }
  // What each robot's stack did (its own statistics, no truth): for reading a run.
  nlohmann::json stacks_json = nlohmann::json::object();
  for (const auto& st : stacks) {
    const auto& ps = st->perception().statistics();
    const auto& ls = st->localization().statistics();
    nlohmann::json tracks = nlohmann::json::array();
    for (const auto& f : st->perception().tracks())
      tracks.push_back({{"id", f.fire_id}, {"position", {f.position.x(), f.position.y(), f.position.z()}}, {"observations", f.observations},
                        {"confidence", f.confidence}, {"kind", sim::fireKindName(f.kind)},
                        {"std_m", std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(f.covariance).eigenvalues().maxCoeff()))}});
    stacks_json[st->name()] = {{"thermal_frames", ps.frames},
                               {"frames_without_pose", ps.frames_without_pose},
                               {"frames_with_lidar", ps.frames_with_lidar},
                               {"perception_errors", ps.errors},
                               {"mcl_steps", ls.steps},
                               {"mcl_updates", ls.updates},
                               {"gps_used", ls.gps_used},
                               {"gps_rejected", ls.gps_rejected},
                               {"relocalizations", ls.relocalizations},
                               {"guard_interventions", st->guard() ? st->guard()->interventions() : 0},
                               {"fire_tracks", tracks}};
  }
  // Wall-clock figures vary from run to run: timing.json, not result.json (which is deterministic).
  nlohmann::json timing = {{"wall_seconds", wall_s}, {"realtime_factor", t / std::max(wall_s, 1e-9)}};
  for (const auto& st : stacks) {
    const auto& ls = st->localization().statistics();
    nlohmann::json r = {{"mcl_ms_per_step", ls.steps ? ls.total_ms / static_cast<double>(ls.steps) : 0.0},
                        {"perception_ms_per_frame", st->perception().statistics().frames
                                                        ? st->perception().statistics().total_ms / static_cast<double>(st->perception().statistics().frames)
                                                        : 0.0}};
    if (st->odometry()) {
      const auto& ms = st->odometry()->statistics().ms_per_scan;
      double sum = 0;
      for (double v : ms) sum += v;
      r["loam_ms_per_scan"] = ms.empty() ? 0.0 : sum / static_cast<double>(ms.size());
      r["loam_results_dropped"] = st->odometry()->droppedResults();
    }
    r["mcl_results_dropped"] = st->localization().droppedResults();
    timing[st->name()] = r;
  }
  nlohmann::json launches = nlohmann::json::array();
  for (const auto& l : station.statistics().launches) launches.push_back({{"robot", l.robot}, {"time_s", l.time_s}});
  const nlohmann::json result = {
      {"scenario", request.scenario.string()},
      {"seed", seed},
      {"fast", request.fast},
      {"score", score.total},
      {"nominal_max", score.nominal_max},
      {"max_achievable", simulation.maxAchievable()},
      {"manual_mode", score.manual_mode},
      {"fires", fires},
      {"allocation", allocation},
      {"retask", retask},
      {"collisions", collisions},
      {"sim_seconds", t},
      {"wall_seconds", wall_s},
      {"min_uav_separation_m", std::isfinite(min_separation) ? nlohmann::json(min_separation) : nlohmann::json(nullptr)},
      {"localization_rmse_m", rmse},
      {"launches", launches},
      {"stacks", stacks_json},
      {"station_holds", station.statistics().holds},
      {"station_swaps", station.statistics().swaps},
      {"prior_map", map_dir.string()},
      {"out", out.string()},
      {"mapped_first", mapped},
  };
  writeWhole(out / "timeline.csv", timeline);
  writeWhole(out / "timing.json", timing.dump(2) + "\n");
  writeWhole(out / "result.json", result.dump(2) + "\n");
  return result;
}

}  // namespace brigade::app
