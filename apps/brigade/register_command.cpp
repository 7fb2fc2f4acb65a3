// brigade register: one cloud against another (ring-free point-to-plane ICP, coarse to fine).
#include <chrono>
#include <iostream>

#include <fmt/format.h>

#include "brigade/core/error.hpp"
#include "brigade/io/pointcloud_io.hpp"
#include "brigade/odometry/registration.hpp"
#include "commands.hpp"
#include "number_list.hpp"

namespace brigade::app {

void addRegisterCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("register", "Register SOURCE onto TARGET (PCD or PLY; point-to-plane ICP, no rings needed)");
  struct Options {
    std::string source, target, init;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("SOURCE", o->source, "cloud to move (PCD or PLY)")->required()->check(CLI::ExistingFile);
  cmd->add_option("TARGET", o->target, "cloud to move it onto (PCD or PLY)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--init", o->init, "initial guess x,y,z,roll,pitch,yaw of T_target_source [m, rad]");
  cmd->add_flag("--json", o->json, "print the result as JSON");
  cmd->callback([o, &action] {
    action = [o] {
      Pose3 init = Pose3::Identity();
      if (!o->init.empty()) {
        const auto v = parseNumberList(o->init, "--init", 6, "x,y,z,roll,pitch,yaw");
        init = makePose(v[0], v[1], v[2], v[3], v[4], v[5]);
      }
      const auto source = io::readPointCloud(o->source);
      const auto target = io::readPointCloud(o->target);
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = odometry::registerClouds(source.points, target.points, init);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (r.source_points == 0) throw FileError(o->source, "no valid point (all at the origin or not finite)");
      if (r.target_points == 0) throw FileError(o->target, "no valid point (all at the origin or not finite)");
      nlohmann::json transform = nlohmann::json::array();
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) transform.push_back(r.target_from_source.matrix()(i, j));
      const RollPitchYaw rpy = rollPitchYawOf(r.target_from_source.linear());
      const Eigen::Vector3d t = r.target_from_source.translation();
      const nlohmann::json j = {{"source", o->source},
                                {"target", o->target},
                                {"mode", "point-to-plane ICP (ring-free)"},
                                {"transform", transform},
                                {"xyz_rpy", {t.x(), t.y(), t.z(), rpy.roll, rpy.pitch, rpy.yaw}},
                                {"converged", r.converged},
                                {"fitness", r.fitness},
                                {"rmse_m", r.rmse_m},
                                {"iterations", r.iterations},
                                {"source_points", r.source_points},
                                {"target_points", r.target_points},
                                {"ms", ms}};
      if (o->json) {
        printJson(j);
      } else {
        std::cout << "T_target_source (maps source points into the target frame):\n";
        for (int i = 0; i < 4; ++i)
          std::cout << fmt::format("  {:12.6f} {:12.6f} {:12.6f} {:12.6f}\n", r.target_from_source.matrix()(i, 0),
                                   r.target_from_source.matrix()(i, 1), r.target_from_source.matrix()(i, 2),
                                   r.target_from_source.matrix()(i, 3));
        std::cout << fmt::format("fitness {:.3f}, rmse {:.3f} m, {} iterations, {:.0f} ms\n", r.fitness, r.rmse_m, r.iterations, ms);
      }
      if (!r.converged) {
        std::cerr << fmt::format("brigade: registration did not converge: {:.0f} % of the source matched (need {:.0f} %); "
                                 "give a closer --init\n", 100.0 * r.fitness, 100.0 * odometry::RegistrationParams{}.min_fitness);
        return 4;
      }
      return 0;
    };
  });
}

}  // namespace brigade::app
