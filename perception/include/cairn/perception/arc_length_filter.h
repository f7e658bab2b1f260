#pragma once
// Trajectory filtering in local coordinates (Allen, Timcenko, Yoshimi & Michelman 1991, section 4):
// the arc length s between triangulated positions is Rice-distributed around the true step s0
// (eq. 7-11), so s0 is recovered from the smoothed moments s1 = E[s], s2^2 = E[s^2] (eq. 12-18);
// the smoothing is a Kaiser-window moving average (section 4.3); prediction follows the
// constant-curvature model v = s0 / T, kappa = tan(phi0) / s0 (eq. 4-5); a fixed-gain
// alpha-beta-gamma filter keeps producing set-points at the servo rate (section 4.4).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::perception {

/// u(x) of eq. 13: E[s] = sigma * u(s0 / sigma).
double RiceMeanFactor(double x);
/// u1(x) = sqrt(x^2 + 2) / u(x) (eq. 16); decreasing from 2/sqrt(pi) at 0 to 1 at infinity.
double RiceMomentRatio(double x);
/// Density f(s) of eq. 11 (with the exponent's 2 sigma^2 that the printed eq. 10 drops).
double RiceDensity(double s, double s0, double sigma);

struct ArcLengthEstimate {
  double s0 = 0, sigma = 0;
};
/// Inverts eq. 12 and 14 for (s0, sigma) from s1 = E[s] and s2 = sqrt(E[s^2]) (eq. 16-18), via a
/// table of u1 and interpolation as the paper suggests, refined by Newton. A ratio p = s2/s1 above
/// 2/sqrt(pi) (pure noise) gives s0 = 0; p <= 1 gives sigma = 0. nullopt for invalid input.
std::optional<ArcLengthEstimate> EstimateArcLength(double s1, double s2);

/// Kaiser window design of section 4.3 (Oppenheim & Schafer): order M = (A - 7.95) / (14.36 dw),
/// beta from the stop-band attenuation A; weights w(n), n = 0..M, normalised to sum 1.
struct KaiserWindow {
  int order = 0;
  double beta = 0;
  std::vector<double> weights;
};
KaiserWindow DesignKaiser(double attenuation_db, double transition_width);

struct TrackSample {
  double t;
  Eigen::Vector3d p_W;
};

struct Prediction {
  Eigen::Vector3d position, velocity;  // at t_last + horizon
  double curvature = 0;                // kappa = tan(phi0) / s0
  double s0 = 0, sigma = 0, phi0 = 0;
  Eigen::Vector3d filtered_last;       // filtered position at the last sample time
  int stride = 1;                      // samples per chord used (T = stride * sample period)
  double heading_last = 0;             // direction of motion at the last sample [rad]
  double speed = 0;                    // v = s0 / T [m/s]
  double vz = 0;                       // [m/s]
  double t_last = 0;
};

/// Position `tau` seconds after the last sample on the predicted constant-curvature arc.
Eigen::Vector3d Extrapolate(const Prediction& prediction, double tau);

/// The whole chain on samples (uniform period assumed, the mean spacing is used): per-step arc
/// length s, squared arc length and bending phi in the XY plane (z as a Cartesian rate),
/// Kaiser-smoothed, moments inverted to s0, then the local frame transform of eq. 6 propagated
/// from the smoothed position to the last sample and `horizon` seconds beyond it.
/// Needs at least 3 samples; returns an error message otherwise.
Result<Prediction> PredictTrack(const std::vector<TrackSample>& samples, double horizon,
                                       const KaiserWindow& window);

/// Fixed-gain alpha-beta-gamma tracker (position, velocity, acceleration per axis).
class AlphaBetaGamma {
 public:
  AlphaBetaGamma(double alpha, double beta, double gamma) : a_(alpha), b_(beta), g_(gamma) {}
  /// Predicts to time t (no measurement: the set-point the servo needs).
  Eigen::Vector3d PredictAt(double t) const;
  /// Predicts to t and corrects with measurement z.
  void Update(double t, const Eigen::Vector3d& z);
  bool initialised() const { return n_ >= 1; }

 private:
  double a_, b_, g_;
  int n_ = 0;
  double t_ = 0;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero(),
                  acc_ = Eigen::Vector3d::Zero();
};

}  // namespace cairn::perception
