#include "cairn/perception/motion_energy.h"

#include <Eigen/Dense>
#include <cmath>

namespace cairn::perception {

GrayImage GaussianSmooth(const GrayImage& in, double sigma) {
  if (sigma <= 0) return in;
  const int r = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<float> k(2 * r + 1);
  float sum = 0;
  for (int i = -r; i <= r; ++i) sum += k[i + r] = std::exp(-0.5 * i * i / (sigma * sigma));
  for (float& v : k) v /= sum;
  GrayImage tmp = in, out = in;
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x) {
      float acc = 0;
      for (int i = -r; i <= r; ++i) acc += k[i + r] * in.At(std::clamp(x + i, 0, in.width - 1), y);
      tmp.At(x, y) = acc;
    }
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x) {
      float acc = 0;
      for (int i = -r; i <= r; ++i) acc += k[i + r] * tmp.At(x, std::clamp(y + i, 0, in.height - 1));
      out.At(x, y) = acc;
    }
  return out;
}

MotionCentroid MotionEnergyCentroid(const GrayImage& f0, const GrayImage& f1, const GrayImage& f2,
                                    double threshold, double sigma, double min_change) {
  MotionCentroid out;
  const int w = f1.width, h = f1.height;
  if (w < 3 || h < 3 || f0.width != w || f2.width != w || f0.height != h || f2.height != h)
    return out;
  const GrayImage s0 = GaussianSmooth(f0, sigma), s1 = GaussianSmooth(f1, sigma),
                  s2 = GaussianSmooth(f2, sigma);
  std::vector<char> moving(static_cast<size_t>(w) * h, 0);
  for (int y = 1; y < h - 1; ++y)
    for (int x = 1; x < w - 1; ++x) {
      const double it = 0.5 * (s2.At(x, y) - s0.At(x, y));  // per frame
      // 3x3 Sobel gradients of the middle frame (divided by 8: per pixel).
      const double ix = (s1.At(x + 1, y - 1) + 2 * s1.At(x + 1, y) + s1.At(x + 1, y + 1) -
                         s1.At(x - 1, y - 1) - 2 * s1.At(x - 1, y) - s1.At(x - 1, y + 1)) / 8.0;
      const double iy = (s1.At(x - 1, y + 1) + 2 * s1.At(x, y + 1) + s1.At(x + 1, y + 1) -
                         s1.At(x - 1, y - 1) - 2 * s1.At(x, y - 1) - s1.At(x + 1, y - 1)) / 8.0;
      const double g = std::hypot(ix, iy);
      if (g < 1e-3 || std::abs(it) < min_change) continue;  // no texture, or no real change
      const double vn = -it / g;  // eq. 3
      if (std::abs(vn) >= threshold) moving[static_cast<size_t>(y) * w + x] = 1;
    }
  // Erode isolated motion pixels (no 8-neighbour moving).
  double sx = 0, sy = 0;
  for (int y = 1; y < h - 1; ++y)
    for (int x = 1; x < w - 1; ++x) {
      if (!moving[static_cast<size_t>(y) * w + x]) continue;
      int neighbours = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          if ((dx || dy) && moving[static_cast<size_t>(y + dy) * w + x + dx]) ++neighbours;
      if (neighbours == 0) continue;
      sx += x;
      sy += y;
      ++out.moving_pixels;
    }
  if (out.moving_pixels == 0) return out;
  out.found = true;
  out.centroid = {sx / out.moving_pixels, sy / out.moving_pixels};
  return out;
}

Eigen::Vector2d Project(const CameraMatrix& P, const Eigen::Vector3d& X) {
  const Eigen::Vector3d x = P * X.homogeneous();
  return x.hnormalized();
}

std::optional<Triangulation> Triangulate(const CameraMatrix& P1, const Eigen::Vector2d& u1,
                                         const CameraMatrix& P2, const Eigen::Vector2d& u2) {
  if (!P1.allFinite() || !P2.allFinite() || !u1.allFinite() || !u2.allFinite()) return std::nullopt;
  Eigen::Matrix4d A;
  A.row(0) = u1.x() * P1.row(2) - P1.row(0);
  A.row(1) = u1.y() * P1.row(2) - P1.row(1);
  A.row(2) = u2.x() * P2.row(2) - P2.row(0);
  A.row(3) = u2.y() * P2.row(2) - P2.row(1);
  for (int r = 0; r < 4; ++r) A.row(r).normalize();
  Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d s = svd.singularValues();
  if (s[2] < 1e-9 * s[0]) return std::nullopt;  // rays parallel / cameras coincide
  const Eigen::Vector4d X = svd.matrixV().col(3);
  if (std::abs(X[3]) < 1e-12) return std::nullopt;  // point at infinity
  Triangulation t;
  t.point = X.hnormalized();
  if ((P1 * X)[2] / X[3] <= 0 || (P2 * X)[2] / X[3] <= 0) return std::nullopt;  // behind a camera
  t.reprojection_rms = std::sqrt(0.5 * ((Project(P1, t.point) - u1).squaredNorm() +
                                        (Project(P2, t.point) - u2).squaredNorm()));
  return t;
}

CameraMatrix LookAtCamera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double f,
                          double cx, double cy) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);  // image y points "down" relative to world up
  Eigen::Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  Eigen::Matrix3d K;
  K << f, 0, cx, 0, f, cy, 0, 0, 1;
  CameraMatrix P;
  P.leftCols<3>() = K * R;
  P.col(3) = -K * R * eye;
  return P;
}

}  // namespace cairn::perception
