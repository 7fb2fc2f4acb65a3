// The gust at a UAV from its drift against the commands.
#include "brigade/control/gust_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "brigade/core/random.hpp"

namespace brigade::control {
namespace {

TEST(GustEstimator, FindsASteadyGustFromTheDriftAlone) {
  // Hovering (the autopilot flies zero) with 0.3 x a 2 m/s gust getting through: 0.6 m/s of drift.
  // A gust that never relaxes is found to within 10 %: the filter's prior has gusts relax to calm.
  GustEstimator est;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const double dt = 0.05;
  for (int i = 0; i < 200; ++i) {
    p += 0.3 * Eigen::Vector3d(2.0, -1.0, 0.0) * dt;
    est.update(dt, Eigen::Vector3d::Zero(), p);
  }
  EXPECT_NEAR(est.gust().x(), 2.0, 0.2);
  EXPECT_NEAR(est.gust().y(), -1.0, 0.1);
  EXPECT_NEAR(est.gust().z(), 0.0, 0.05);
}

TEST(GustEstimator, WhatTheAutopilotFliesIsNotAGust) {
  GustEstimator est;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const Eigen::Vector3d flown(1.5, 0.5, -0.2);
  const double dt = 0.05;
  for (int i = 0; i < 200; ++i) {
    p += flown * dt;
    est.update(dt, flown, p);
  }
  EXPECT_LT(est.gust().norm(), 0.01);
}

TEST(GustEstimator, AfterAPauseItStartsOverWhereItIsKeepingTheGust) {
  // Learned 2 m/s, then 3 s in which a guard flew something else (the UAV moved 4 m): restarted
  // there, the move is not a gust, and the gust decays as an OU process over the pause (e^-1).
  GustEstimator est;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const double dt = 0.05;
  for (int i = 0; i < 200; ++i) {
    p += 0.3 * Eigen::Vector3d(2.0, 0.0, 0.0) * dt;
    est.update(dt, Eigen::Vector3d::Zero(), p);
  }
  const double learned = est.gust().x();
  p += Eigen::Vector3d(0, 4.0, 0);
  est.restartAt(3.0, p);
  EXPECT_NEAR(est.gust().x(), learned * std::exp(-1.0), 1e-9);
  for (int i = 0; i < 20; ++i) {
    p += 0.3 * Eigen::Vector3d(2.0, 0.0, 0.0) * dt;
    est.update(dt, Eigen::Vector3d::Zero(), p);
  }
  EXPECT_LT(std::abs(est.gust().y()), 0.05);
  EXPECT_GT(est.gust().x(), learned * std::exp(-1.0));  // on its way back to 2 m/s
}

TEST(GustEstimator, TracksGustsThroughPoseNoiseBetterThanPoseDifferences) {
  // The gusty bench's gusts (2.7 m/s, 3 s) seen through a 20 Hz pose with 0.06 m of noise: the
  // filter's error is well under the gust itself and under the error of a velocity from 0.2 s of
  // pose differences (0.06 sqrt 2 / 0.2 / 0.3 = 1.4 m/s).
  GustEstimatorParams params;
  params.gust_sigma_m_s = 2.7;
  GustEstimator est(params);
  const RandomStream stream(7);
  const double dt = 0.05, tau = 3.0, sigma = 2.7, noise = 0.06;
  const double a = std::exp(-dt / tau), kick = sigma * std::sqrt(1 - a * a);
  double gust = 0, x = 0, err2 = 0, gust2 = 0;
  int n = 0;
  for (int i = 0; i < 6000; ++i) {
    auto rng = stream.at(static_cast<std::uint64_t>(i));
    gust = a * gust + kick * rng.normal();
    x += 0.3 * gust * dt;
    est.update(dt, Eigen::Vector3d::Zero(), Eigen::Vector3d(x + noise * rng.normal(), 0, 0));
    if (i < 200) continue;  // settling
    err2 += (est.gust().x() - gust) * (est.gust().x() - gust);
    gust2 += gust * gust;
    ++n;
  }
  const double rms_error = std::sqrt(err2 / n), rms_gust = std::sqrt(gust2 / n);
  EXPECT_LT(rms_error, 0.5 * rms_gust);
  EXPECT_LT(rms_error, 1.0);
}

}  // namespace
}  // namespace brigade::control
