#pragma once
// Motion energy from image sequences and two-camera triangulation (Allen et al. 1991, section 3):
// smoothed frames, temporal derivative from frames t0 and t2, spatial gradients of t1, normal
// velocity V_n = -I_t / |grad I| (eq. 3), threshold, erosion of isolated pixels, centroid of the
// moving pixels; centroids of two calibrated cameras triangulated by linear least squares.
#include <Eigen/Core>
#include <optional>
#include <vector>

namespace cairn::perception {

struct GrayImage {
  int width = 0, height = 0;
  std::vector<float> pixels;  // row-major
  float At(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
  float& At(int x, int y) { return pixels[static_cast<size_t>(y) * width + x]; }
};

GrayImage GaussianSmooth(const GrayImage& image, double sigma);

struct MotionCentroid {
  bool found = false;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // pixels (x right, y down)
  int moving_pixels = 0;
};

/// `threshold`: minimum |V_n| in pixels per frame. `min_change`: minimum |I_t| (intensity per
/// frame) — without it, sensor noise in flat regions, where |grad I| is tiny, yields huge
/// spurious normal velocities. Frames must share one size.
MotionCentroid MotionEnergyCentroid(const GrayImage& f0, const GrayImage& f1, const GrayImage& f2,
                                    double threshold, double sigma, double min_change = 0.03);

using CameraMatrix = Eigen::Matrix<double, 3, 4>;  // x ~ P [X; 1]

Eigen::Vector2d Project(const CameraMatrix& P, const Eigen::Vector3d& X);

struct Triangulation {
  Eigen::Vector3d point;
  double reprojection_rms = 0;  // pixels
};
/// Linear (DLT) triangulation; nullopt if the rays are (nearly) parallel or a point lies behind
/// a camera.
std::optional<Triangulation> Triangulate(const CameraMatrix& P1, const Eigen::Vector2d& u1,
                                         const CameraMatrix& P2, const Eigen::Vector2d& u2);

/// A pinhole camera at `eye` looking at `target` (y down in the image), focal length in pixels.
CameraMatrix LookAtCamera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double focal,
                          double cx, double cy);

}  // namespace cairn::perception
