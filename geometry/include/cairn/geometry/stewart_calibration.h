#pragma once
// Kinematic calibration and compensation of a Stewart platform (Masory, Wang & Zhuang 2C/2):
// the reduced 42-parameter model (base joints b_i, plate joints p_i, leg offsets), simulated
// measurement campaigns with the paper's injected errors and noise, and two identification
// methods side by side: the paper's pose-error Gauss-Newton with a perturbation Jacobian (one
// forward-kinematics solve per parameter and pose) and a leg-residual Levenberg-Marquardt with
// an analytic Jacobian (no forward kinematics at all).
#include <array>
#include <cstdint>
#include <vector>

#include "cairn/geometry/stewart.h"

namespace cairn::geometry {

/// Reading model: |R p_i + q - b_i| = reading_i + offset_i.
struct CalibrationParams {
  std::array<Eigen::Vector3d, 6> b, p;
  std::array<double, 6> offset{};
  static constexpr int kSize = 42;
  Eigen::Matrix<double, 42, 1> ToVector() const;
  static CalibrationParams FromVector(const Eigen::Matrix<double, 42, 1>& u);
  static CalibrationParams Nominal(const StewartPlatform& platform);
  StewartPlatform Apply(StewartPlatform platform) const;  // b, p replaced (offsets are separate)
};

struct PoseMeasurement {
  PlatformPose pose;  // measured plate pose (e.g. theodolites)
  LegVector readings; // leg-length readings
};

struct CampaignOptions {
  int poses = 8;
  uint32_t seed = 1;
  bool noise = false;
  // 2C/2 section 5 injected errors (uniform, half-widths) and measurement noise [m, rad].
  double base_xy = 0.24 * 0.0254, base_z = 0.12 * 0.0254;
  double plate_xyz = 0.012 * 0.0254;
  double offset = 0.024 * 0.0254;
  double noise_position = 0.0024 * 0.0254;
  double noise_angle = 0.0285 * M_PI / 180;
  double workspace_position = 0.5, workspace_angle = 0.5;  // pose spread around home [m, rad]
};

struct Campaign {
  CalibrationParams truth;
  std::vector<PoseMeasurement> measurements;
};
/// Draws true parameters (nominal + injected errors) and measured poses; the readings are what
/// the true platform's encoders show at the true pose.
Campaign SimulateCampaign(const StewartPlatform& nominal, const CampaignOptions& options);

struct CalibrationResult {
  CalibrationParams params;
  int iterations = 0;
  std::vector<double> rms_history;  // RMS residual after each iteration (legs [m] or pose)
  bool converged = false;
  int forward_solves = 0;
};

/// Leg-residual Levenberg-Marquardt, analytic Jacobian (7 parameters per leg, decoupled).
CalibrationResult CalibrateLegResiduals(const StewartPlatform& nominal,
                                        const std::vector<PoseMeasurement>& measurements,
                                        int max_iterations = 20);
/// The paper's scheme: pose errors from forward kinematics, perturbation Jacobian, Gauss-Newton
/// with the pseudo-inverse.
CalibrationResult CalibratePerturbation(const StewartPlatform& nominal,
                                        const std::vector<PoseMeasurement>& measurements,
                                        int max_iterations = 10);

/// Pose error (position norm, orientation angle) of the platform driven with readings computed
/// by `model` when the real platform has `truth`, averaged over `poses`.
struct PoseError {
  double position = 0, orientation = 0;
};
PoseError CompensatedPoseError(const StewartPlatform& nominal, const CalibrationParams& truth,
                               const CalibrationParams& model,
                               const std::vector<PlatformPose>& poses);

/// Compensation (2C/2 section 4, reduced model): readings to command for a desired pose.
LegVector CompensatedReadings(const CalibrationParams& model, const PlatformPose& desired);

}  // namespace cairn::geometry
