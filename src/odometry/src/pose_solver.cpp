#include "brigade/odometry/pose_solver.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

namespace brigade::odometry {

namespace {

struct LineResidual {
  Eigen::Vector3d q, a, b;
  template <class T>
  bool operator()(const T* x, T* r) const {
    const T qp[3] = {T(q.x()), T(q.y()), T(q.z())};
    T p[3];
    ceres::AngleAxisRotatePoint(x, qp, p);
    for (int i = 0; i < 3; ++i) p[i] += x[3 + i];
    const T pa[3] = {p[0] - T(a.x()), p[1] - T(a.y()), p[2] - T(a.z())};
    const T pb[3] = {p[0] - T(b.x()), p[1] - T(b.y()), p[2] - T(b.z())};
    const double inv = 1.0 / (a - b).norm();
    r[0] = (pa[1] * pb[2] - pa[2] * pb[1]) * inv;
    r[1] = (pa[2] * pb[0] - pa[0] * pb[2]) * inv;
    r[2] = (pa[0] * pb[1] - pa[1] * pb[0]) * inv;
    return true;
  }
};

struct PlaneResidual {
  Eigen::Vector3d q, n;
  double d;
  template <class T>
  bool operator()(const T* x, T* r) const {
    const T qp[3] = {T(q.x()), T(q.y()), T(q.z())};
    T p[3];
    ceres::AngleAxisRotatePoint(x, qp, p);
    r[0] = (p[0] + x[3]) * n.x() + (p[1] + x[4]) * n.y() + (p[2] + x[5]) * n.z() + d;
    return true;
  }
};

struct GravityResidual {
  Eigen::Vector3d up, target;
  double w;
  template <class T>
  bool operator()(const T* x, T* r) const {
    const T u[3] = {T(up.x()), T(up.y()), T(up.z())};
    T v[3];
    ceres::AngleAxisRotatePoint(x, u, v);
    for (int i = 0; i < 3; ++i) r[i] = (v[i] - T(target[i])) * w;
    return true;
  }
};

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

PoseIncrement solvePoseIncrement(const std::vector<LineMatch>& lines, const std::vector<PlaneMatch>& planes,
                                 const std::optional<GravityPrior>& gravity, double huber_m, int max_iterations) {
  PoseIncrement inc;
  inc.matches = static_cast<int>(lines.size() + planes.size());
  // Information per direction at the guess (the Jacobians at zero increment).
  for (const auto& m : planes) {
    inc.translation_information += m.normal * m.normal.transpose();
    const Eigen::Vector3d jr = m.q.cross(m.normal);
    inc.rotation_information += jr * jr.transpose();
  }
  for (const auto& m : lines) {
    const Eigen::Vector3d u = (m.b - m.a).normalized();
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - u * u.transpose();
    inc.translation_information += P;
    const Eigen::Matrix3d Jr = -P * skew(m.q);
    inc.rotation_information += Jr.transpose() * Jr;
  }
  if (inc.matches == 0) return inc;

  double x[6] = {0, 0, 0, 0, 0, 0};
  ceres::Problem::Options po;
  po.enable_fast_removal = false;
  ceres::Problem problem(po);
  ceres::LossFunction* loss = new ceres::HuberLoss(huber_m);
  problem.AddParameterBlock(x, 6);
  for (const auto& m : lines)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LineResidual, 3, 6>(new LineResidual{m.q, m.a, m.b}), loss, x);
  for (const auto& m : planes)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PlaneResidual, 1, 6>(new PlaneResidual{m.q, m.normal, m.offset}),
                             loss, x);
  if (gravity && gravity->weight > 0)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GravityResidual, 3, 6>(
                                 new GravityResidual{gravity->guessed_up, gravity->measured_up, gravity->weight}),
                             nullptr, x);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  options.max_num_iterations = max_iterations;
  options.minimizer_progress_to_stdout = false;
  options.logging_type = ceres::SILENT;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  inc.rotation = Eigen::Vector3d(x[0], x[1], x[2]);
  inc.translation = Eigen::Vector3d(x[3], x[4], x[5]);
  inc.final_cost = summary.final_cost;
  if (!inc.rotation.allFinite() || !inc.translation.allFinite()) {
    inc.rotation.setZero();
    inc.translation.setZero();
  }
  return inc;
}

Pose3 applyIncrement(const PoseIncrement& inc, const Eigen::Vector3d& centre, const Pose3& guess) {
  Pose3 delta = Pose3::Identity();
  const double angle = inc.rotation.norm();
  if (angle > 0) delta.linear() = Eigen::AngleAxisd(angle, inc.rotation / angle).toRotationMatrix();
  delta.translation() = centre - delta.linear() * centre + inc.translation;
  Pose3 out = delta * guess;
  out.linear() = nearestRotation(out.linear());
  return out;
}

}  // namespace brigade::odometry
