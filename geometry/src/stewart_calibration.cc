#include "cairn/geometry/stewart_calibration.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace cairn::geometry {

using Vec42 = Eigen::Matrix<double, 42, 1>;

Vec42 CalibrationParams::ToVector() const {
  Vec42 u;
  for (int i = 0; i < 6; ++i) {
    u.segment<3>(3 * i) = b[i];
    u.segment<3>(18 + 3 * i) = p[i];
    u[36 + i] = offset[i];
  }
  return u;
}

CalibrationParams CalibrationParams::FromVector(const Vec42& u) {
  CalibrationParams c;
  for (int i = 0; i < 6; ++i) {
    c.b[i] = u.segment<3>(3 * i);
    c.p[i] = u.segment<3>(18 + 3 * i);
    c.offset[i] = u[36 + i];
  }
  return c;
}

CalibrationParams CalibrationParams::Nominal(const StewartPlatform& platform) {
  CalibrationParams c;
  c.b = platform.p_BBi;
  c.p = platform.p_PPi;
  return c;
}

StewartPlatform CalibrationParams::Apply(StewartPlatform platform) const {
  platform.p_BBi = b;
  platform.p_PPi = p;
  return platform;
}

LegVector CompensatedReadings(const CalibrationParams& m, const PlatformPose& desired) {
  const Eigen::Matrix3d R = RotationFromRpy(desired.rpy);
  LegVector readings;
  for (int i = 0; i < 6; ++i)
    readings[i] = (R * m.p[i] + desired.p_BP - m.b[i]).norm() - m.offset[i];
  return readings;
}

Campaign SimulateCampaign(const StewartPlatform& nominal, const CampaignOptions& o) {
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Campaign c;
  c.truth = CalibrationParams::Nominal(nominal);
  for (int i = 0; i < 6; ++i) {
    c.truth.b[i] += Eigen::Vector3d(o.base_xy * u(rng), o.base_xy * u(rng), o.base_z * u(rng));
    c.truth.p[i] += Eigen::Vector3d(o.plate_xyz * u(rng), o.plate_xyz * u(rng), o.plate_xyz * u(rng));
    c.truth.offset[i] = o.offset * u(rng);
  }
  const StewartPlatform real = c.truth.Apply(nominal);
  while (static_cast<int>(c.measurements.size()) < o.poses) {
    PlatformPose pose = nominal.home;
    pose.p_BP += o.workspace_position * Eigen::Vector3d(u(rng), u(rng), u(rng));
    pose.rpy += o.workspace_angle * Eigen::Vector3d(u(rng), u(rng), u(rng));
    if (!CheckPose(real, pose).empty()) continue;  // only poses the real platform can reach
    PoseMeasurement m;
    m.readings = CompensatedReadings(c.truth, pose);  // what the encoders show there
    m.pose = pose;
    if (o.noise) {
      m.pose.p_BP += o.noise_position * Eigen::Vector3d(u(rng), u(rng), u(rng));
      m.pose.rpy += o.noise_angle * Eigen::Vector3d(u(rng), u(rng), u(rng));
    }
    c.measurements.push_back(m);
  }
  return c;
}

CalibrationResult CalibrateLegResiduals(const StewartPlatform& nominal,
                                        const std::vector<PoseMeasurement>& ms,
                                        int max_iterations) {
  CalibrationResult result;
  result.params = CalibrationParams::Nominal(nominal);
  std::vector<Eigen::Matrix3d> R(ms.size());
  for (size_t j = 0; j < ms.size(); ++j) R[j] = RotationFromRpy(ms[j].pose.rpy);
  // Each leg's 7 parameters (b_i, p_i, offset_i) appear only in that leg's residuals.
  auto leg_residuals = [&](int i, const Eigen::Matrix<double, 7, 1>& x, Eigen::VectorXd* r,
                           Eigen::MatrixXd* J) {
    r->resize(ms.size());
    if (J) J->resize(ms.size(), 7);
    for (size_t j = 0; j < ms.size(); ++j) {
      const Eigen::Vector3d l = R[j] * x.segment<3>(3) + ms[j].pose.p_BP - x.head<3>();
      const double len = l.norm();
      (*r)[j] = len - ms[j].readings[i] - x[6];
      if (J) {
        const Eigen::Vector3d n = l / len;
        J->block<1, 3>(j, 0) = -n.transpose();                 // d/d b_i
        J->block<1, 3>(j, 3) = (R[j].transpose() * n).transpose();  // d/d p_i
        (*J)(j, 6) = -1.0;                                      // d/d offset_i
      }
    }
  };
  std::array<Eigen::Matrix<double, 7, 1>, 6> x;
  for (int i = 0; i < 6; ++i) x[i] << nominal.p_BBi[i], nominal.p_PPi[i], 0.0;
  for (int it = 0; it < max_iterations; ++it) {
    double sum = 0, step = 0;
    for (int i = 0; i < 6; ++i) {
      Eigen::VectorXd r;
      Eigen::MatrixXd J;
      leg_residuals(i, x[i], &r, &J);
      const Eigen::Matrix<double, 7, 7> A = J.transpose() * J;
      const double lambda = 1e-12 * A.trace();
      const Eigen::Matrix<double, 7, 1> dx =
          (A + lambda * Eigen::Matrix<double, 7, 7>::Identity()).ldlt().solve(-J.transpose() * r);
      x[i] += dx;
      step = std::max(step, dx.cwiseAbs().maxCoeff());
      leg_residuals(i, x[i], &r, nullptr);
      sum += r.squaredNorm();
    }
    result.iterations = it + 1;
    result.rms_history.push_back(std::sqrt(sum / (6.0 * ms.size())));
    // Converged when the step is at rounding level or the residual stopped improving.
    const size_t n = result.rms_history.size();
    if (step < 1e-12 || (n >= 2 && result.rms_history[n - 1] > 0.999 * result.rms_history[n - 2])) {
      result.converged = true;
      break;
    }
  }
  for (int i = 0; i < 6; ++i) {
    result.params.b[i] = x[i].head<3>();
    result.params.p[i] = x[i].segment<3>(3);
    result.params.offset[i] = x[i][6];
  }
  return result;
}

namespace {
// 2C/2 eq. 7-8: pose error of measured X^m relative to computed X, as [delta r; delta p].
Eigen::Matrix<double, 6, 1> PoseErrorVector(const PlatformPose& computed,
                                            const PlatformPose& measured) {
  const Eigen::Matrix3d Rc = RotationFromRpy(computed.rpy), Rm = RotationFromRpy(measured.rpy);
  const Eigen::Matrix3d dR = Rc.transpose() * (Rm - Rc);  // X^-1 (X^m - X), rotation part
  Eigen::Matrix<double, 6, 1> dx;
  dx << 0.5 * (dR(2, 1) - dR(1, 2)), 0.5 * (dR(0, 2) - dR(2, 0)), 0.5 * (dR(1, 0) - dR(0, 1)),
      Rc.transpose() * (measured.p_BP - computed.p_BP);
  return dx;
}

std::optional<PlatformPose> ForwardWithParams(const StewartPlatform& nominal,
                                              const CalibrationParams& params,
                                              const LegVector& readings, const PlatformPose& guess,
                                              int* solves) {
  ++*solves;
  LegVector legs;
  for (int i = 0; i < 6; ++i) legs[i] = readings[i] + params.offset[i];
  auto s = ForwardNewton(params.Apply(nominal), legs, guess, 30);
  if (!s) return std::nullopt;
  return s->pose;
}
}  // namespace

CalibrationResult CalibratePerturbation(const StewartPlatform& nominal,
                                        const std::vector<PoseMeasurement>& ms,
                                        int max_iterations) {
  CalibrationResult result;
  result.params = CalibrationParams::Nominal(nominal);
  Vec42 u = result.params.ToVector();
  const int s = static_cast<int>(ms.size());
  for (int it = 0; it < max_iterations; ++it) {
    const CalibrationParams current = CalibrationParams::FromVector(u);
    Eigen::VectorXd dx(6 * s);
    std::vector<PlatformPose> computed(s);
    for (int j = 0; j < s; ++j) {
      auto pose = ForwardWithParams(nominal, current, ms[j].readings, ms[j].pose, &result.forward_solves);
      if (!pose) return result;
      computed[j] = *pose;
      dx.segment<6>(6 * j) = PoseErrorVector(*pose, ms[j].pose);
    }
    result.rms_history.push_back(std::sqrt(dx.squaredNorm() / (6.0 * s)));
    if (dx.cwiseAbs().maxCoeff() < 1e-12) {
      result.converged = true;
      break;
    }
    // Perturbation Jacobian (2C/2 eq. 13): one forward solve per parameter and pose.
    Eigen::MatrixXd J(6 * s, 42);
    const double h = 1e-7;
    for (int k = 0; k < 42; ++k) {
      Vec42 up = u;
      up[k] += h;
      const CalibrationParams perturbed = CalibrationParams::FromVector(up);
      for (int j = 0; j < s; ++j) {
        auto pose = ForwardWithParams(nominal, perturbed, ms[j].readings, computed[j], &result.forward_solves);
        if (!pose) return result;
        J.block<6, 1>(6 * j, k) = PoseErrorVector(computed[j], *pose) / h;
      }
    }
    // delta u = J^+ delta x (2C/2 step 7), via complete orthogonal decomposition.
    u += J.completeOrthogonalDecomposition().solve(dx);
    result.iterations = it + 1;
  }
  result.params = CalibrationParams::FromVector(u);
  return result;
}

PoseError CompensatedPoseError(const StewartPlatform& nominal, const CalibrationParams& truth,
                               const CalibrationParams& model,
                               const std::vector<PlatformPose>& poses) {
  PoseError e;
  const StewartPlatform real = truth.Apply(nominal);
  for (const auto& desired : poses) {
    const LegVector readings = CompensatedReadings(model, desired);
    LegVector legs;
    for (int i = 0; i < 6; ++i) legs[i] = readings[i] + truth.offset[i];
    auto reached = ForwardNewton(real, legs, desired);
    if (!reached) continue;
    e.position += (reached->pose.p_BP - desired.p_BP).norm();
    e.orientation += Eigen::AngleAxisd(RotationFromRpy(reached->pose.rpy).transpose() *
                                       RotationFromRpy(desired.rpy)).angle();
  }
  e.position /= std::max<size_t>(1, poses.size());
  e.orientation /= std::max<size_t>(1, poses.size());
  return e;
}

}  // namespace cairn::geometry
