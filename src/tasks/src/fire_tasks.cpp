#include "brigade/tasks/fire_tasks.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "brigade/core/polyline.hpp"

namespace brigade::tasks {

std::string FireDetection3DTask::check(const FireDetection3DGoal& goal) {
  if (!(goal.duration_s > 0) || !std::isfinite(goal.duration_s)) return fmt::format("FireDetection3D: duration {} s must be positive", goal.duration_s);
  if (!goal.near_path.empty() && !(goal.within_m > 0)) return fmt::format("FireDetection3D: within {} m must be positive", goal.within_m);
  return {};
}

void FireDetection3DTask::start(const FireDetection3DGoal& goal, Time now) {
  goal_ = goal;
  until_ = now + secondsToDuration(goal.duration_s);
  source_.setActive(true);
}

bool FireDetection3DTask::confirmed(const msgs::FireDetection& fire) const {
  if (fire.observations < params_.min_observations) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(fire.covariance, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff())) <= params_.max_position_std_m;
}

TaskStep FireDetection3DTask::step(Time now, FireDetection3DFeedback& feedback, FireDetection3DResult& result) {
  const auto tracks = source_.tracks();
  feedback.candidates = 0;
  const msgs::FireDetection* best = nullptr;
  for (const auto& t : tracks) {
    if (goal_.kind != msgs::FireKind::Unknown && t.kind != goal_.kind) continue;
    if (!goal_.near_path.empty() && closestOnPath(goal_.near_path, t.position).distance_m > goal_.within_m) continue;
    ++feedback.candidates;
    if (confirmed(t) && (!best || t.covariance.trace() < best->covariance.trace())) best = &t;
  }
  if (best) {
    result.found = true;
    result.fire = *best;
    source_.setActive(false);
    return TaskStep::Succeeded;
  }
  if (now >= until_) {
    result.found = false;
    result.message = fmt::format("no fire confirmed in {:.0f} s ({} candidates)", goal_.duration_s, feedback.candidates);
    source_.setActive(false);
    return TaskStep::Succeeded;
  }
  return TaskStep::Running;
}

void FireDetection3DTask::stop(FireDetection3DResult& result) {
  source_.setActive(false);
  result.message = "detection stopped";
}

std::string FireExtinguishTask::check(const FireExtinguishGoal& goal) {
  auto it = behaviours_.find(goal.variant);
  if (it == behaviours_.end()) return fmt::format("FireExtinguish: this robot has no {} behaviour", toString(goal.variant));
  if (!goal.fire_position.allFinite()) return "FireExtinguish: the fire position is not finite";
  return it->second->check(goal);
}

void FireExtinguishTask::start(const FireExtinguishGoal& goal, Time now) {
  active_ = behaviours_.at(goal.variant);
  active_->start(goal, now);
}

TaskStep FireExtinguishTask::step(Time now, FireExtinguishFeedback& feedback, FireExtinguishResult& result) {
  const TaskStep s = active_->step(now, feedback, result);
  if (s != TaskStep::Running) active_ = nullptr;
  return s;
}

void FireExtinguishTask::stop(FireExtinguishResult& result) {
  if (active_) active_->stop(result);
  active_ = nullptr;
}

}  // namespace brigade::tasks
