#pragma once
// Stereo matching with Walsh coefficients (Adjouadi, Candocia & Riley, 2D/2): per row of a
// rectified, Gaussian-smoothed pair, the sequency-ordered Walsh coefficients a_i(xi) of a sliding
// n-wide window (eq. 10); features where |a_1| (first derivative) peaks and a_2 (second
// derivative) crosses zero (6.1); matching by steps 1-5 of section 6.2 (reference row with fewer
// features, strongest features first, psi = sum |a_i - b_i| minimum, consistency of the two
// strongest matches within epsilon, matched features removed).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::perception {

struct GrayImage {
  int width = 0, height = 0;
  std::vector<float> data;  // row-major, gray levels 0..255
  float at(int x, int y) const { return data[static_cast<size_t>(y) * width + x]; }
};

struct WalshStereoOptions {
  int window = 8;            // n: 4, 8 or 16
  double sigma = 1.0;        // Gaussian pre-filter (0: none)
  int max_disparity = 64;    // pixels; matches must have 0 <= x_left - x_right <= this
  double epsilon = 1.0;      // consistency tolerance |d_ref - d_nref| [pixels] (step 4)
  double feature_threshold = 1.0;  // |a_1| >= threshold * n (gray levels x pixels) to be a feature
  int threads = 1;           // 2: rows split between two threads (same disparities, bit for bit)
};

Status ValidateStereo(const GrayImage& left, const GrayImage& right,
                      const WalshStereoOptions& options);

struct StereoStats {
  int features_left = 0, features_right = 0, matches = 0;
  double milliseconds = 0;
};

struct StereoResult {
  GrayImage disparity;  // left-image pixels; 0 where no feature was matched
  StereoStats stats;
};

/// Requires ValidateStereo to pass.
StereoResult MatchWalshStereo(const GrayImage& left, const GrayImage& right, const WalshStereoOptions& options);

/// Sequency-ordered Walsh transform of n = 2^k samples (fast Walsh-Hadamard + Gray-code reorder).
std::vector<double> SequencyWalsh(const std::vector<double>& x);
/// WAL(i, j) of the sequency-ordered kernel (eq. 3), +1/-1.
int WalshKernel(int n, int i, int j);

/// Pinhole camera of the rectified pair: Z = f B / d for disparity d (pixels). 2D/2's eq. 1 uses
/// a positive image plane with the lens at z = -f: d = f B / (f + Z1), Z1 measured from the image
/// plane, i.e. Z1 = Z - f (docs/world_model.md).
struct StereoCamera {
  double focal_px = 0, baseline_m = 0, cx = 0, cy = 0;
};
/// Left-camera 3-D points (x right, y down, z forward) of every matched pixel.
std::vector<std::array<double, 3>> DisparityToPoints(const GrayImage& disparity, const StereoCamera& camera);

}  // namespace cairn::perception
