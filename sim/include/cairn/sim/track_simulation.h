#pragma once
// Simulated tracking run after Allen et al. 1991 section 6: a model train on an oval track at
// 10-20 cm/s seen by two fixed 256x256 cameras at 60 Hz (simple projection renderer with texture,
// pixel noise and a moving shadow), motion-energy centroids triangulated to 3-D, a 0.25 s vision
// delay, and three estimators of the *current* position side by side: the paper's local-frame
// filter with prediction, a Cartesian constant-velocity Kalman filter and a constant-acceleration
// one (both also predicting across the delay).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/common/result.h"

namespace cairn::sim {

struct TrackSimulationOptions {
  double seconds = 20.0;
  double speed = 0.15;       // [m/s]
  double frame_rate = 60.0;  // [Hz]
  double delay = 0.25;       // vision latency [s]
  double pixel_noise = 0.02; // image noise (intensity units, signal ~1)
  bool shadow = true;
  uint32_t seed = 1;
};

struct TrackSimulationRow {
  double t = 0;
  Eigen::Vector3d truth = Eigen::Vector3d::Zero(), raw = Eigen::Vector3d::Zero(),
                  paper = Eigen::Vector3d::Zero(), cv = Eigen::Vector3d::Zero(),
                  ca = Eigen::Vector3d::Zero();  // raw = newest (delayed) measurement
  double s1 = 0, s0 = 0;                      // smoothed raw step and recovered step (Fig. 12)
};

struct TrackSimulationResult {
  std::vector<TrackSimulationRow> rows;
  int frames = 0, measurements = 0, missed = 0;
  double rms_raw = 0, rms_paper = 0, rms_cv = 0, rms_ca = 0;  // position error vs truth [m]
  double rms_triangulation = 0;  // raw measurement vs truth at its own time [m]
  double cv_q = 0, ca_q = 0;     // best process noise found for the Kalman filters
};

TrackSimulationResult SimulateTrack(const TrackSimulationOptions& options);

/// Writes `dir`/track.csv, `dir`/track_s.png (raw s1 vs recovered s0, Fig. 12) and
/// `dir`/track_xy.png (raw vs filtered positions, Fig. 13).
Status WriteTrackOutputs(const TrackSimulationResult& result, const std::string& dir);

}  // namespace cairn::sim
